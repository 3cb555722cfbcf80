// The `blendmap` command line end to end: a good run writes every output in its documented format; every kind of
// bad input exits non-zero with a message naming the problem and leaves no output behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/formats/pc2.h"
#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace fs = std::filesystem;
using blendmap::test::runCli;
using blendmap::test::TempDir;

namespace {
using blendmap::test::slurp;

std::string firstLine(const std::string& path) {
  std::ifstream in(path);
  std::string l;
  std::getline(in, l);
  return l;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = blendmap::test::writeTinyRig(dir.str("rig"));
    take = blendmap::test::writeTinyTake(dir.str("take.csv"));
  }
  // Runs a command that must fail: non-zero exit, `needle` in the message, and no output folder created.
  void expectFailure(const std::string& args, const std::string& needle) {
    const std::string out = dir.str("out-fail");
    auto r = runCli(args + " --out '" + out + "'");
    EXPECT_NE(r.exitCode, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a failed run left " << out << " behind";
    // Nothing half-written beside it either (staging folders are hidden siblings).
    for (const auto& e : fs::directory_iterator(dir.path()))
      EXPECT_EQ(e.path().filename().string().find(".out-fail"), std::string::npos) << e.path();
  }
  std::string retarget(const std::string& extra = "") {
    return "retarget --rig '" + rig + "' --take '" + take + "' " + extra;
  }
  TempDir dir{"blendmap-cli"};
  std::string rig, take;
};

}  // namespace

TEST_F(CliTest, RetargetWritesEveryOutputInItsFormat) {
  const std::string out = dir.str("out");
  auto r = runCli(retarget("--out '" + out + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("label flips"), std::string::npos) << r.output;
  EXPECT_EQ(firstLine(out + "/labels.csv"), "frame,marker,vertex,pose_a,pose_b,w0,wa,wb");
  EXPECT_EQ(firstLine(out + "/curves.csv"), "frame,brow_L,brow_R,jawOpen,pucker,smile_L,smile_R");
  // 40 frames x 25 markers rows plus the header.
  std::ifstream labels(out + "/labels.csv");
  int lines = 0;
  for (std::string l; std::getline(labels, l);) ++lines;
  EXPECT_EQ(lines, 1 + 40 * 25);

  // PC2 header, read byte by byte.
  const std::string pc2 = slurp(out + "/mesh.pc2");
  ASSERT_GE(pc2.size(), 32u);
  EXPECT_EQ(pc2.substr(0, 12), std::string("POINTCACHE2\0", 12));
  int32_t version, points, samples;
  float start, rate;
  std::memcpy(&version, pc2.data() + 12, 4);
  std::memcpy(&points, pc2.data() + 16, 4);
  std::memcpy(&start, pc2.data() + 20, 4);
  std::memcpy(&rate, pc2.data() + 24, 4);
  std::memcpy(&samples, pc2.data() + 28, 4);
  EXPECT_EQ(version, 1);
  EXPECT_EQ(points, 256);
  EXPECT_EQ(samples, 40);
  EXPECT_EQ(start, 0.0f);
  EXPECT_EQ(rate, 1.0f);
  EXPECT_EQ(pc2.size(), 32u + 40u * 256u * 12u);

  auto report = blendmap::core::Json::parseFile(out + "/report.json");
  for (const char* key :
       {"solver", "ks", "kt", "frames", "features", "labels", "metrics", "timings", "graph", "per_frame"})
    EXPECT_TRUE(report.contains(key)) << key;
  EXPECT_EQ(report.find("frames")->asNumber(), 40);
  EXPECT_EQ(report.find("features")->asNumber(), 25);
  EXPECT_EQ(report.find("labels")->asNumber(), 15);
  for (const char* key : {"marker_rms", "label_flips", "edge_discontinuity", "poses_per_frame"})
    EXPECT_TRUE(report.find("metrics")->contains(key)) << key;
  for (const char* key : {"unary_ms_per_frame", "solve_ms_per_frame"})
    EXPECT_TRUE(report.find("timings")->contains(key)) << key;
  EXPECT_TRUE(report.find("graph")->contains("edges"));
  ASSERT_EQ(report.find("per_frame")->size(), 40u);
  for (const char* key : {"frame", "energy", "unary", "temporal", "spatial"})
    EXPECT_TRUE(report.find("per_frame")->asArray()[5].contains(key)) << key;
  // The clean take is reproduced closely (rig units; the blobs move markers by up to 1.5).
  EXPECT_LT(report.find("metrics")->find("marker_rms")->asNumber(), 0.1);
}

TEST_F(CliTest, RerunReplacesOutputsAndKeepsOtherFiles) {
  const std::string out = dir.str("out");
  fs::create_directories(out);
  { std::ofstream(out + "/notes.txt") << "mine"; }
  ASSERT_EQ(runCli(retarget("--out '" + out + "'")).exitCode, 0);
  ASSERT_EQ(runCli(retarget("--solver independent --out '" + out + "'")).exitCode, 0);
  EXPECT_EQ(slurp(out + "/notes.txt"), "mine");
  EXPECT_NE(slurp(out + "/report.json").find("\"independent\""), std::string::npos);
}

TEST_F(CliTest, FailedRunLeavesAnExistingOutputUntouched) {
  const std::string out = dir.str("out");
  ASSERT_EQ(runCli(retarget("--out '" + out + "'")).exitCode, 0);
  const std::string before = slurp(out + "/report.json");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + dir.str("nope.csv") + "' --out '" + out + "'");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_EQ(slurp(out + "/report.json"), before);
  EXPECT_EQ(blendmap::test::listFiles(out),
            (std::vector<std::string>{"curves.csv", "labels.csv", "mesh.pc2", "report.json"}));
}

TEST_F(CliTest, TruncatedObj) {
  const std::string full = slurp(rig + "/smile_L.obj");
  { std::ofstream(rig + "/smile_L.obj") << full.substr(0, full.size() / 3) << "v 1.0 2"; }
  expectFailure(retarget(), "smile_L.obj");
}

TEST_F(CliTest, PoseWithOtherVertexCount) {
  const std::string full = slurp(rig + "/brow_R.obj");
  { std::ofstream(rig + "/brow_R.obj") << "v 0 0 0\n" << full; }
  expectFailure(retarget(), "brow_R.obj");
}

TEST_F(CliTest, PoseWithOtherFaces) {
  std::string full = slurp(rig + "/pucker.obj");
  const size_t f = full.find("\nf ");
  full.replace(f, 3, "\nf 3 ");  // first face gets an extra corner
  { std::ofstream(rig + "/pucker.obj") << full; }
  expectFailure(retarget(), "pucker.obj");
}

TEST_F(CliTest, RigWithoutNeutral) {
  fs::rename(rig + "/Neutral.obj", rig + "/base.obj");
  expectFailure(retarget(), "neutral");
}

TEST_F(CliTest, NanSample) {
  { std::ofstream(take, std::ios::app) << "40,v15,nan,0,0\n"; }
  expectFailure(retarget(), ":1002:");
}

TEST_F(CliTest, MalformedNumber) {
  { std::ofstream(take, std::ios::app) << "40,v15,1.0,zero,0\n"; }
  expectFailure(retarget(), "'zero' is not a number");
}

TEST_F(CliTest, UnknownMarkerWithoutMap) {
  { std::ofstream(take, std::ios::app) << "3,nose_tip,0,0,4\n"; }
  expectFailure(retarget(), "nose_tip");
}

TEST_F(CliTest, MarkerMissingFromMap) {
  { std::ofstream(dir.str("map.csv")) << "marker,vertex\nv15,15\n"; }
  { std::ofstream(take, std::ios::app) << "3,chin,0,0,4\n"; }
  expectFailure(retarget("--map '" + dir.str("map.csv") + "'"), "chin");
}

TEST_F(CliTest, MapVertexOutsideRig) {
  { std::ofstream(dir.str("map.csv")) << "marker,vertex\nv15,15\nv99,5000\n"; }
  expectFailure(retarget("--map '" + dir.str("map.csv") + "'"), "map.csv:3");
}

TEST_F(CliTest, MarkerVertexOutsideRig) {
  { std::ofstream(take, std::ios::app) << "3,v9999,0,0,4\n"; }
  expectFailure(retarget(), "v9999");
}

TEST_F(CliTest, UnknownStableMarker) {
  expectFailure(retarget("--stable v17,v20,forehead"), "forehead");
}

TEST_F(CliTest, NeutralFrameWithTooFewMarkers) {
  // Frame 0 keeps only two markers.
  std::ifstream in(take);
  std::ostringstream kept;
  std::string l;
  int frame0 = 0;
  while (std::getline(in, l)) {
    if (l.rfind("0,", 0) == 0 && ++frame0 > 2) continue;
    kept << l << "\n";
  }
  { std::ofstream(take) << kept.str(); }
  expectFailure(retarget(), "neutral frame 0");
}

TEST_F(CliTest, EmptyTake) {
  { std::ofstream(take) << "frame,marker,x,y,z\n"; }
  expectFailure(retarget(), "no samples");
  { std::ofstream(take) << ""; }
  expectFailure(retarget(), "empty");
}

TEST_F(CliTest, WrongPaths) {
  expectFailure("retarget --rig '" + dir.str("no-rig") + "' --take '" + take + "'", "no-rig");
  expectFailure("retarget --rig '" + rig + "' --take '" + dir.str("no-take.csv") + "'", "no-take.csv");
  expectFailure(retarget("--map '" + dir.str("no-map.csv") + "'"), "no-map.csv");
  expectFailure(retarget("--truth '" + dir.str("no-truth.pc2") + "'"), "no-truth.pc2");
  auto r = runCli(retarget("--out '" + dir.str("missing-parent/out") + "'"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("missing-parent"), std::string::npos) << r.output;
}

TEST_F(CliTest, TruthOfAnotherRig) {
  {
    std::ofstream o(dir.str("truth.pc2"), std::ios::binary);
    blendmap::core::Pc2Writer w(o, {10, 0.0f, 1.0f, 40});
    for (int f = 0; f < 40; ++f) w.write(Eigen::MatrixXd::Zero(10, 3));
  }
  expectFailure(retarget("--truth '" + dir.str("truth.pc2") + "'"), "10 points");
}

TEST_F(CliTest, AbsurdParameters) {
  expectFailure(retarget("--ks -1"), "--ks");
  expectFailure(retarget("--kt abc"), "--kt must be a number");
  expectFailure(retarget("--ks 1e12"), "--ks");
  expectFailure(retarget("--max-sweeps 0"), "--max-sweeps");
  expectFailure(retarget("--damping 1.5"), "--damping");
  expectFailure(retarget("--holdout 1"), "--holdout");
  expectFailure(retarget("--solver magic"), "magic");
  expectFailure(retarget("--neutral-frame 12345"), "12345");
  expectFailure(retarget("--graph ring"), "ring");
  expectFailure(retarget("--frobnicate 3"), "unknown option --frobnicate");
  expectFailure("retarget --take '" + take + "'", "missing --rig");
}

// Issue 11's options: the neutral window, the displacement, stable-marker and cost-scale choices, each refused with
// the accepted values when wrong, and each decision stated in report.json.
TEST_F(CliTest, TakeDecisionsAreOptionsAndAreStatedInTheReport) {
  expectFailure(retarget("--neutral-frames 5-2"), "--neutral-frames");
  expectFailure(retarget("--neutral-frames a-b"), "--neutral-frames");
  expectFailure(retarget("--neutral-frames 0-99999"), "99999");
  expectFailure(retarget("--neutral-frame 3 --neutral-frames 0-4"), "--neutral-frames");
  expectFailure(retarget("--displacement actor"), "auto, rig, take");
  expectFailure(retarget("--stable-choice skull"), "auto, rig, take");
  expectFailure(retarget("--cost-scale mean"), "take, rig, raw");
  expectFailure(retarget("--raw-costs"), "unknown option --raw-costs");

  // The tiny take is made on the tiny rig, neutral at frame 0 only: auto measures from the rig's neutral.
  const std::string out = dir.str("out-default");
  auto r = runCli(retarget("--cost-scale rig --out '" + out + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("displacement from the rig's neutral"), std::string::npos) << r.output;
  const auto report = blendmap::core::Json::parseFile(out + "/report.json");
  const auto* align = report.find("alignment");
  ASSERT_NE(align, nullptr);
  EXPECT_EQ(align->find("neutral_frames")->asNumber(), 1);
  EXPECT_EQ(align->find("displacement_requested")->asString(), "auto");
  EXPECT_EQ(align->find("displacement")->asString(), "rig") << "the tiny take is made on the tiny rig";
  EXPECT_FALSE(align->find("displacement_reason")->asString().empty());
  const auto* costs = report.find("costs");
  ASSERT_NE(costs, nullptr);
  EXPECT_EQ(costs->find("scale")->asString(), "rig");
  EXPECT_EQ(costs->find("scale_requested")->asString(), "rig");
  const double sigma2 = costs->find("sigma2")->asNumber();
  EXPECT_EQ(sigma2, costs->find("rig_sigma2")->asNumber());
  EXPECT_NEAR(costs->find("ks_absolute")->asNumber(), 0.1 * sigma2, 1e-9 * sigma2) << "the default k_s is 0.1";

  // Frames 0-4 hold expressions: their median is no rig neutral, which the decision sees.
  const std::string window = dir.str("out-window");
  r = runCli(retarget("--neutral-frames 0-4 --out '" + window + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("neutral frames 0-4 (median)"), std::string::npos) << r.output;
  const auto w = blendmap::core::Json::parseFile(window + "/report.json");
  EXPECT_EQ(w.find("alignment")->find("neutral_frames")->asNumber(), 5);
  EXPECT_EQ(w.find("alignment")->find("displacement")->asString(), "take");

  const std::string forced = dir.str("out-forced");
  r = runCli(retarget("--displacement take --stable-choice take --out '" + forced + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto f = blendmap::core::Json::parseFile(forced + "/report.json");
  EXPECT_EQ(f.find("alignment")->find("displacement")->asString(), "take");
  EXPECT_EQ(f.find("alignment")->find("stable_choice")->asString(), "take");
  EXPECT_EQ(f.find("costs")->find("scale")->asString(), "take");
  EXPECT_NEAR(f.find("costs")->find("sigma2")->asNumber(), f.find("costs")->find("take_sigma2")->asNumber(), 1e-12);
}

TEST_F(CliTest, SynthBadInput) {
  const std::string curves = dir.str("curves.csv");
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "'", "curves.csv");
  { std::ofstream(curves) << "Timecode,BlendShapeCount,Frown\n00:00:00:01.000,1,0.5\n"; }
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "'", "none of its channels");
  { std::ofstream(curves) << "Timecode,BlendShapeCount,JawOpen\n00:00:00:01.000,1,0.5\n00:00:00:02.0\n"; }
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "'", "curves.csv:3");
  { std::ofstream(curves) << "Timecode,BlendShapeCount,JawOpen\n00:00:00:01.000,1,0.5\n00:00:00:02.000,1,0.7\n"; }
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "' --markers 0", "--markers");
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "' --occlusion 2", "--occlusion");
  expectFailure("synth --rig '" + rig + "' --curves '" + curves + "' --markers 500", "500 markers");
}

TEST_F(CliTest, SynthThenRetargetRecoversTheTruth) {
  const std::string curves = dir.str("curves.csv");
  {
    std::ofstream o(curves);
    // Two poses whose weights stay inside the paper's simplex (wa + wb <= 1), so a pose set can represent them.
    o << "Timecode,BlendShapeCount,JawOpen,SmileLeft,TongueOut\n";
    for (int f = 0; f < 60; ++f)
      o << "00:00:01:" << (f < 10 ? "0" : "") << f << ".000,3," << 0.3 + 0.3 * std::sin(f / 9.0) << ","
        << 0.2 + 0.2 * std::cos(f / 7.0) << ",0.1\n";
  }
  const std::string s = dir.str("synth");
  auto r = runCli("synth --rig '" + rig + "' --curves '" + curves + "' --out '" + s +
                  "' --markers 30 --unit-scale 10 --head-motion --seed 3");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(blendmap::test::listFiles(s),
            (std::vector<std::string>{"map.csv", "markers.csv", "truth.pc2", "truth_curves.csv"}));
  EXPECT_NE(r.output.find("TongueOut"), std::string::npos) << "unmatched channels are listed\n" << r.output;
  auto solve = [&](const std::string& solver) {
    const std::string out = dir.str("out-" + solver);
    auto rr = runCli("retarget --rig '" + rig + "' --take '" + s + "/markers.csv' --map '" + s + "/map.csv' --truth '" +
                     s + "/truth.pc2' --solver " + solver + " --out '" + out + "'");
    EXPECT_EQ(rr.exitCode, 0) << rr.output;
    return blendmap::core::Json::parseFile(out + "/report.json");
  };
  // The independent solve is exact on noise-free data up to what stabilisation leaves: alignment undid the unit
  // scale, the offset and the head motion.
  auto report = solve("independent");
  const auto* m = report.find("metrics");
  ASSERT_TRUE(m->contains("dense_rms"));
  ASSERT_TRUE(m->contains("jitter_ratio"));
  EXPECT_NEAR(report.find("alignment")->find("scale")->asNumber(), 0.1, 1e-6);
  EXPECT_LT(m->find("dense_rms")->asNumber(), 0.05 * m->find("dense_rms_do_nothing")->asNumber());
  // BP trades some error for stable labels: the temporal term keeps a label until its error outweighs k_t per
  // changed pose, so it is not exact, but it is far better than doing nothing.
  report = solve("bp");
  m = report.find("metrics");
  EXPECT_LT(m->find("dense_rms")->asNumber(), 0.4 * m->find("dense_rms_do_nothing")->asNumber());
}

TEST(Cli, HelpListsCommandsAndOptions) {
  auto r = runCli("--help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* c : {"retarget", "synth", "demo"}) EXPECT_NE(r.output.find(c), std::string::npos) << c;
  r = runCli("retarget --help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* o :
       {"--rig", "--take", "--map", "--solver", "--ks", "--kt", "--neutral-frame", "--stable", "--truth", "--out"})
    EXPECT_NE(r.output.find(o), std::string::npos) << o;
  r = runCli("synth --help");
  for (const char* o : {"--markers", "--noise", "--head-motion", "--occlusion", "--unit-scale", "--seed"})
    EXPECT_NE(r.output.find(o), std::string::npos) << o;
  r = runCli("frobnicate");
  EXPECT_NE(r.exitCode, 0);
}

// Numbers are decimal and finite: strtod (behind the old parser and CLI11's own conversion) reads 0x10 as 16, takes
// inf and nan, and a later check saw only the number. Each is now refused where it is read, naming the option and
// the range, with exit code 2 (a bad command line).
TEST_F(CliTest, NumbersAreDecimalFiniteAndInRange) {
  for (const std::string v :
       {"0x10", "0X1p3", "inf", "-inf", "nan", "infinity", "3abc", "1e999", " 1", "1 ", "1e", ".", "", "1,5", "--"}) {
    auto r = runCli(retarget("--ks '" + v + "' --out '" + dir.str("out") + "'"));
    EXPECT_EQ(r.exitCode, 2) << v << "\n" << r.output;
    EXPECT_NE(r.output.find("--ks must be a number in [0, 1000000] (got '" + v + "')"), std::string::npos) << v << "\n"
                                                                                                           << r.output;
  }
  // Integer options take no fraction, exponent or hex, and nothing beyond int (here beyond their own range).
  for (const std::string v : {"0x10", "6.0", "1e3", "6e0", "2147483648", "99999999999999999999", "-0", "+"}) {
    auto r = runCli(retarget("--max-sweeps '" + v + "' --out '" + dir.str("out") + "'"));
    EXPECT_EQ(r.exitCode, 2) << v << "\n" << r.output;
    EXPECT_NE(r.output.find("--max-sweeps must be an integer in [1, 10000] (got '" + v + "')"), std::string::npos)
        << v << "\n"
        << r.output;
  }
  auto r = runCli(retarget("--neutral-frame 4294967296 --out '" + dir.str("out") + "'"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--neutral-frame must be an integer in [-1, 1000000000] (got '4294967296')"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.str("out")));

  // What a person writes for a number still reads as that number, up to the ends of the ranges: the report says
  // which values the solve used.
  const std::string out = dir.str("accepted");
  r = runCli(retarget("--ks 1e-1 --kt +.25 --max-sweeps 007 --damping 0.999 --tolerance 1E-5 --out '" + out + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto report = blendmap::core::Json::parseFile(out + "/report.json");
  EXPECT_EQ(report.find("ks")->asNumber(), 0.1);
  EXPECT_EQ(report.find("kt")->asNumber(), 0.25);
  EXPECT_EQ(report.find("bp")->find("max_sweeps")->asNumber(), 7);
  EXPECT_EQ(report.find("bp")->find("damping")->asNumber(), 0.999);
  EXPECT_EQ(report.find("bp")->find("tolerance")->asNumber(), 1e-5);
}

// A preset's bad value is the preset's fault: the message names the file, the key and what the option accepts, and
// the exit code is that of a bad input file (1), not of a bad command line (2).
TEST_F(CliTest, PresetErrorsNameTheFileTheKeyAndTheRange) {
  struct Case {
    std::string json, needle;
  };
  const Case cases[] = {
      {R"({"damping": 5})", R"("damping" must be a number in [0, 0.999] (got '5'))"},
      {R"({"max-sweeps": 6.5})", R"("max-sweeps" must be an integer in [1, 10000] (got '6.5'))"},
      {R"({"ks": "0x10"})", R"("ks" must be a number in [0, 1000000] (got '0x10'))"},
      {R"({"solver": "magic"})", R"("solver" must be one of bp, independent, global, sets (got 'magic'))"},
      {R"({"ks": true})", R"("ks" must be a number or a string)"},
      {R"({"frobnicate": 1})", R"("frobnicate" is not an option of blendmap retarget)"},
      {R"({"preset": "other.json"})", R"("preset" is not an option)"},
      {R"([1, 2])", "a preset is a JSON object"},
  };
  for (const auto& c : cases) {
    const std::string preset = dir.write("bad-preset.json", c.json);
    const std::string out = dir.str("out-fail");
    auto r = runCli(retarget("--preset '" + preset + "' --out '" + out + "'"));
    EXPECT_EQ(r.exitCode, 1) << c.json << "\n" << r.output;
    EXPECT_NE(r.output.find(preset + ": " + c.needle), std::string::npos) << c.json << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  expectFailure(retarget("--preset '" + dir.str("no-preset.json") + "'"), "no-preset.json");

  // Options given on the command line win over the preset; the rest come from it.
  const std::string preset = dir.write("good.json", R"({"description": "x", "ks": 0.3, "kt": 0.4, "damping": 0.5,
                                                        "cold-start": true, "max-sweeps": 9})");
  const std::string out = dir.str("out");
  auto r = runCli(retarget("--preset '" + preset + "' --ks 0.2 --out '" + out + "'"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto report = blendmap::core::Json::parseFile(out + "/report.json");
  EXPECT_EQ(report.find("ks")->asNumber(), 0.2);
  EXPECT_EQ(report.find("kt")->asNumber(), 0.4);
  EXPECT_EQ(report.find("bp")->find("damping")->asNumber(), 0.5);
  EXPECT_EQ(report.find("bp")->find("max_sweeps")->asNumber(), 9);

  // The presets the project ships all apply.
  for (const auto& e : fs::directory_iterator(fs::path(blendmap::test::sourceDir()) / "assets" / "presets")) {
    auto rr = runCli(retarget("--preset '" + e.path().string() + "' --quiet --out '" + dir.str("out-shipped") + "'"));
    EXPECT_EQ(rr.exitCode, 0) << e.path() << "\n" << rr.output;
  }
}

// The options blendmap-studio shares with `blendmap retarget` are declared once (app/options/solve_options.h), so
// both programs refuse the same values with the same words (before, --damping stopped at 0.999 in one and at 0.99 in
// the other) and accept the same values up to the ends of the ranges.
TEST_F(CliTest, SharedOptionLimitsAreEnforcedAlikeByBlendmapAndTheStudio) {
  if (!blendmap::test::haveStudio()) GTEST_SKIP() << "blendmap-studio is not built (BLENDMAP_BUILD_STUDIO=OFF)";
  auto message = [](const std::string& output, const std::string& program) {
    const size_t at = output.find(program + ": ");
    return at == std::string::npos
               ? "(no '" + program + ": ' in: " + output + ")"
               : output.substr(at + program.size() + 2, output.find('\n', at) - at - program.size() - 2);
  };
  for (const std::string bad : {"--damping 0.9995", "--damping 0.99999", "--damping 1", "--ks -1", "--kt 0x10",
                                "--ks inf", "--max-sweeps 0", "--max-sweeps 1e3", "--solver magic",
                                "--displacement sideways", "--neutral-frame -2", "--fps 0", "--fps nan"}) {
    const auto cli = runCli(retarget(bad + " --out '" + dir.str("out") + "'"));
    const auto studio = blendmap::test::runStudioWithoutDisplay(bad);
    EXPECT_EQ(cli.exitCode, 2) << bad << "\n" << cli.output;
    EXPECT_EQ(studio.exitCode, 2) << bad << "\n" << studio.output;
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_EQ(message(cli.output, "blendmap retarget").rfind(option + " must be ", 0), 0u) << cli.output;
    EXPECT_EQ(message(cli.output, "blendmap retarget"), message(studio.output, "blendmap-studio")) << bad;
  }
  // The ends of the ranges are accepted by both: the CLI solves, the studio gets past its arguments to the display
  // (exit code 3 without one).
  const std::string edges = "--damping 0.999 --ks 1000000 --kt 0 --max-sweeps 10000 --neutral-frame -1 --fps 100000";
  const auto cli = runCli(retarget(edges + " --quiet --out '" + dir.str("out-edges") + "'"));
  EXPECT_EQ(cli.exitCode, 0) << cli.output;
  const auto studio = blendmap::test::runStudioWithoutDisplay(edges);
  EXPECT_EQ(studio.exitCode, 3) << studio.output;
  EXPECT_NE(studio.output.find("no display"), std::string::npos) << studio.output;
  // And both print the same help line for a shared option.
  auto helpLine = [](const std::string& help, const std::string& option) {
    const size_t at = help.find("  " + option + " ");
    return at == std::string::npos ? std::string("(missing)") : help.substr(at, help.find('\n', at) - at);
  };
  const auto cliHelp = runCli("retarget --help"), studioHelp = blendmap::test::runStudioWithoutDisplay("--help");
  for (const char* option : {"--damping", "--ks", "--kt", "--max-sweeps", "--neutral-frame", "--fps"}) {
    EXPECT_EQ(helpLine(cliHelp.output, option), helpLine(studioHelp.output, option)) << option;
    EXPECT_NE(helpLine(cliHelp.output, option), "(missing)") << option;
  }
}
