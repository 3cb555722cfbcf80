// Session files: every double survives any number of save/load cycles bit-identical, a section of the wrong type
// is an error naming the file and the key (not a silent demo), and absurd values are refused with the accepted
// range, the command line's where it has one (core/retarget/solve_limits.h).

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/studio/session.h"
#include "core/retarget/solve_limits.h"
#include "core/util/error.h"
#include "core/util/text_file.h"
#include "studio_test_support.h"
#include "support/oracles.h"

namespace fs = std::filesystem;
using namespace blendmap;
using studio::test::TempDir;

namespace {

uint64_t bits(double v) {
  return std::bit_cast<uint64_t>(v);
}
uint32_t bits(float v) {
  return std::bit_cast<uint32_t>(v);
}

// A double in [lo, hi) with all 52 mantissa bits random, so no short decimal writes it exactly.
double fullDouble(blendmap::test::Rng& rng, double lo, double hi) {
  const uint64_t mantissa = ((uint64_t(rng.raw()) << 32) | rng.raw()) >> 12;
  return lo + (hi - lo) * (static_cast<double>(mantissa) / 4503599627370496.0);
}

studio::Session awkwardSession(const fs::path& project) {
  studio::Session s;
  s.source.demo = false;
  s.source.rig = (project / "rig").string();
  s.source.take = (project / "take.csv").string();
  s.source.fps = 30000.0 / 1001.0;  // NTSC: 29.97002997...
  s.source.neutralFrame = 12;
  s.source.mapEdits = {{"Nose", 17}};
  s.params.ks = 0.1;
  s.params.kt = 1.0 / 3.0;
  s.params.bp.damping = 0.123456789012345678;
  s.params.bp.maxSweeps = 7;
  s.camera.target = Eigen::Vector3f(0.1f, -1.0f / 3.0f, 1e-7f);
  s.camera.yaw = 0.7853982f;
  s.camera.pitch = -0.1f;
  s.camera.distance = 123.456789f;
  s.camera.sceneRadius = 1.0f / 3.0f;
  s.view.errorScale = 0.1 + 0.2;  // 0.30000000000000004
  s.playback.speed = 2.0 / 3.0;
  s.playback.frame = 5;
  return s;
}

void expectBitIdentical(const studio::Session& a, const studio::Session& b, const std::string& when) {
  EXPECT_EQ(bits(a.source.fps), bits(b.source.fps)) << when;
  EXPECT_EQ(bits(a.params.ks), bits(b.params.ks)) << when;
  EXPECT_EQ(bits(a.params.kt), bits(b.params.kt)) << when;
  EXPECT_EQ(bits(a.params.bp.damping), bits(b.params.bp.damping)) << when;
  EXPECT_EQ(a.params.bp.maxSweeps, b.params.bp.maxSweeps) << when;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(a.camera.target[k]), bits(b.camera.target[k])) << when;
  EXPECT_EQ(bits(a.camera.yaw), bits(b.camera.yaw)) << when;
  EXPECT_EQ(bits(a.camera.pitch), bits(b.camera.pitch)) << when;
  EXPECT_EQ(bits(a.camera.distance), bits(b.camera.distance)) << when;
  EXPECT_EQ(bits(a.camera.sceneRadius), bits(b.camera.sceneRadius)) << when;
  EXPECT_EQ(bits(a.view.errorScale), bits(b.view.errorScale)) << when;
  EXPECT_EQ(bits(a.playback.speed), bits(b.playback.speed)) << when;
  EXPECT_EQ(a.source, b.source) << when;
  EXPECT_EQ(a.playback.frame, b.playback.frame) << when;
}

}  // namespace

TEST(SessionNumbers, AwkwardDoublesSurviveTenSaveLoadCycles) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "rig");
  tmp.write("take.csv", "frame,marker,x,y,z\n");
  const studio::Session original = awkwardSession(tmp.path());
  const std::string file = tmp.str("awkward.session.json");
  studio::saveSessionFile(original, file);
  const std::string firstText = core::readTextFile(file, "session");
  studio::Session current = original;
  for (int cycle = 1; cycle <= 10; ++cycle) {
    current = studio::loadSessionFile(file);
    expectBitIdentical(original, current, "after load " + std::to_string(cycle));
    studio::saveSessionFile(current, file);
    EXPECT_EQ(core::readTextFile(file, "session"), firstText) << "the file changed on save " << cycle;
  }
}

TEST(SessionNumbers, RandomDoublesInTheirRangesSurviveTenCycles) {
  TempDir tmp;
  blendmap::test::Rng rng(29);
  const std::string file = tmp.str("random.session.json");
  for (int rep = 0; rep < 40; ++rep) {
    studio::Session s;  // a demo session: doubles only, no files needed
    // Tiny and huge values as well as everyday ones, each with a full mantissa.
    const double scale = std::pow(10.0, rng.integer(-12, 5));
    s.params.ks = fullDouble(rng, 0.0, scale);
    s.params.kt = fullDouble(rng, 0.0, scale);
    s.params.bp.damping = fullDouble(rng, 0.0, 0.999);
    s.view.errorScale = fullDouble(rng, 0.0, 10.0);
    s.playback.speed = fullDouble(rng, 0.05, 4.0);
    s.camera.yaw = static_cast<float>(fullDouble(rng, -7.0, 7.0));
    s.camera.distance = static_cast<float>(fullDouble(rng, 1e-3, 1e4));
    const studio::Session original = s;
    for (int cycle = 1; cycle <= 10; ++cycle) {
      studio::saveSessionFile(s, file);
      s = studio::loadSessionFile(file);
    }
    expectBitIdentical(original, s, "random session " + std::to_string(rep));
  }
}

namespace {
// The error loading a session file holding `text`, or "" when it loads.
std::string loadError(const TempDir& tmp, const std::string& text) {
  const std::string file = tmp.write("user.session.json", text);
  try {
    studio::loadSessionFile(file);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}
std::string session(const std::string& members) {
  return R"({"format": "blendmap-studio session", "version": 1, )" + members + "}";
}
}  // namespace

TEST(SessionValidation, ASectionOfTheWrongTypeIsAnErrorNamingTheFileAndTheKey) {
  TempDir tmp;
  ASSERT_EQ(loadError(tmp, session(R"("document": {"demo": true})")), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("document": "x")", "\"document\""},
      {R"("document": [1, 2])", "\"document\""},
      {R"("params": 3)", "\"params\""},
      {R"("camera": [])", "\"camera\""},
      {R"("view": true)", "\"view\""},
      {R"("playback": "fast")", "\"playback\""},
      {R"("view": {"layers": 1})", "\"view.layers\""},
      {R"("view": {"layers": {"mesh": "yes"}})", "\"view.layers.mesh\""},
      {R"("camera": {"target": "origin"})", "\"camera.target\""},
      {R"("camera": {"target": [1, 2]})", "\"camera.target\""},
      {R"("camera": {"target": [1, "y", 3]})", "\"camera.target[1]\""},
      {R"("document": {"demo": "no"})", "\"document.demo\""},
      {R"("document": {"demo": false, "rig": 5})", "\"document.rig\""},
      {R"("document": {"demo": false, "stable": "A,B"})", "\"document.stable\""},
      {R"("document": {"demo": false, "stable": ["A", 2]})", "\"document.stable[1]\""},
      {R"("document": {"demo": false, "displacement": "head"})", "\"document.displacement\""},
      {R"("document": {"map_edits": {"Nose": 3}})", "\"document.map_edits\""},
      {R"("document": {"map_edits": [3]})", "\"document.map_edits[0]\""},
      {R"("document": {"map_edits": [{"vertex": 3}]})", "\"document.map_edits[0].marker\""},
      {R"("document": {"map_edits": [{"marker": "Nose"}]})", "\"document.map_edits[0].vertex\""},
      {R"("params": {"ks": "high"})", "\"params.ks\""},
      {R"("params": {"max_sweeps": true})", "\"params.max_sweeps\""},
      {R"("view": {"mode": 2})", "\"view.mode\""},
      {R"("view": {"coloring": "rainbow"})", "\"view.coloring\""},
  };
  for (const auto& [members, key] : cases) {
    const std::string msg = loadError(tmp, session(members));
    ASSERT_FALSE(msg.empty()) << members << " loaded";
    EXPECT_NE(msg.find("user.session.json"), std::string::npos) << members << ": " << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << members << ": " << msg;
  }
  // The message says what was wanted and what was found.
  EXPECT_NE(loadError(tmp, session(R"("document": "x")")).find("should be an object but is a string"),
            std::string::npos);
}

TEST(SessionValidation, AbsurdValuesAreRefusedNamingTheKeyAndTheRange) {
  namespace lim = core::limits;
  TempDir tmp;
  struct Case {
    std::string members, key, range;
  };
  const std::vector<Case> cases = {
      {R"("params": {"ks": -1})", "\"params.ks\"", lim::kKs.text()},
      {R"("params": {"ks": 1e300})", "\"params.ks\"", lim::kKs.text()},
      {R"("params": {"kt": -0.5})", "\"params.kt\"", lim::kKt.text()},
      {R"("params": {"damping": 5})", "\"params.damping\"", "[0, 0.999]"},
      {R"("params": {"damping": 1})", "\"params.damping\"", "[0, 0.999]"},
      {R"("params": {"damping": -0.1})", "\"params.damping\"", "[0, 0.999]"},
      {R"("params": {"max_sweeps": 0})", "\"params.max_sweeps\"", "[1, 10000]"},
      {R"("params": {"max_sweeps": 1e20})", "\"params.max_sweeps\"", "[1, 10000]"},
      {R"("document": {"demo": false, "fps": 0})", "\"document.fps\"", lim::kFps.text()},
      {R"("document": {"demo": false, "fps": -30})", "\"document.fps\"", lim::kFps.text()},
      {R"("document": {"demo": false, "neutral_frame": 1e20})", "\"document.neutral_frame\"", lim::kFrameNumber.text()},
      {R"("document": {"map_edits": [{"marker": "Nose", "vertex": -5}]})", "\"document.map_edits[0].vertex\"", "[0,"},
      {R"("camera": {"distance": 0})", "\"camera.distance\"", "["},
      {R"("camera": {"yaw": 1e300})", "\"camera.yaw\"", "["},
      {R"("camera": {"target": [0, 1e30, 0]})", "\"camera.target[1]\"", "["},
      {R"("view": {"error_scale": -1})", "\"view.error_scale\"", "[0,"},
      {R"("view": {"selected_feature": 1e20})", "\"view.selected_feature\"", "[-1,"},
      {R"("playback": {"frame": -1})", "\"playback.frame\"", "[0,"},
      {R"("playback": {"speed": 0})", "\"playback.speed\"", "["},
      {R"("version": 0)", "\"version\"", "[1,"},
  };
  for (const auto& c : cases) {
    const std::string msg = loadError(tmp, session(c.members));
    ASSERT_FALSE(msg.empty()) << c.members << " loaded";
    EXPECT_NE(msg.find("user.session.json"), std::string::npos) << c.members << ": " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.members << ": " << msg;
    EXPECT_NE(msg.find("accepted range " + c.range), std::string::npos) << c.members << ": " << msg;
  }
  // Counts and indices are whole numbers.
  const std::string half = loadError(tmp, session(R"("params": {"max_sweeps": 2.5})"));
  EXPECT_NE(half.find("\"params.max_sweeps\" = 2.5 should be a whole number"), std::string::npos) << half;
  // The bounds themselves are accepted, as on the command line.
  studio::Session edge = studio::loadSessionFile(
      tmp.write("edge.json", session(R"("params": {"ks": 0, "kt": 1e6, "damping": 0.999, "max_sweeps": 10000})")));
  EXPECT_EQ(edge.params.ks, 0.0);
  EXPECT_EQ(edge.params.kt, 1e6);
  EXPECT_EQ(edge.params.bp.damping, 0.999);
  EXPECT_EQ(edge.params.bp.maxSweeps, 10000);
  // A newer file is still told apart from a broken one.
  EXPECT_NE(loadError(tmp, session(R"("version": 3)")).find("newer blendmap-studio"), std::string::npos);
}

// Version 2 (issue 11) saves the displacement, stable-marker and cost-scale choices; a version-1 session said
// nothing of them and was solved with the rig's neutral, the rig's stable markers and the rig's cost scale, so it
// must reopen with exactly those (not with today's defaults, which would change what the user saw).
TEST(SessionVersions, Version1ReopensWithTheRigChoicesAndVersion2KeepsEveryChoice) {
  TempDir tmp;
  const std::string v1 = tmp.write("v1.session.json", session(R"("document": {"demo": true})"));
  const studio::Session old = studio::loadSessionFile(v1);
  EXPECT_EQ(old.source.displacement, core::DisplacementReference::RigNeutral);
  EXPECT_EQ(old.source.stableChoice, core::StableChoice::Rig);
  EXPECT_EQ(old.source.costScale, core::CostScale::Rig);

  const std::string v2 = tmp.write(
      "v2.session.json", R"({"format": "blendmap-studio session", "version": 2, "document": {"demo": true}})");
  const studio::Session fresh = studio::loadSessionFile(v2);
  EXPECT_EQ(fresh.source.displacement, core::DisplacementReference::Auto);
  EXPECT_EQ(fresh.source.stableChoice, core::StableChoice::Auto);
  EXPECT_EQ(fresh.source.costScale, core::CostScale::Take);

  studio::Session s;
  s.source.displacement = core::DisplacementReference::NeutralFrame;
  s.source.stableChoice = core::StableChoice::Take;
  s.source.costScale = core::CostScale::Raw;
  const std::string path = tmp.str("round.session.json");
  studio::saveSessionFile(s, path);
  const studio::Session back = studio::loadSessionFile(path);
  EXPECT_EQ(back.source.displacement, core::DisplacementReference::NeutralFrame);
  EXPECT_EQ(back.source.stableChoice, core::StableChoice::Take);
  EXPECT_EQ(back.source.costScale, core::CostScale::Raw);
  EXPECT_NE(core::readTextFile(path, "session").find("\"version\": 2"), std::string::npos);

  EXPECT_NE(loadError(tmp, session(R"("document": {"demo": true, "cost_scale": "median"})")).find("cost_scale"),
            std::string::npos);
}
