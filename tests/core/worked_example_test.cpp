// The README's worked example (ICT-FaceKit + the real Live Link recording, 100 markers) must give the same outputs
// as the commit before the layered architecture (issue 9): labels byte-identical, the blended mesh within float
// rounding, the report's metrics unchanged. tests/data/worked_example_reference.json holds what af50039 wrote
// (labels' SHA-256, per-frame sums and sums of squares of mesh.pc2, the numeric metrics); this suite regenerates
// the take with `synth`, runs `retarget` for three solvers and compares. Needs ../shared/data (skips without it).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/util/json.h"
#include "support/test_support.h"

using blendmap::core::Json;
using blendmap::test::runCli;
using blendmap::test::runCommand;

namespace {

class WorkedExample : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    data = blendmap::test::sharedDataDir();
    if (data.empty()) return;
    dir = new blendmap::test::TempDir("blendmap-worked");
    auto r = blendmap::test::synthWorkedExample(data, dir->str("take"));
    synthOk = r.exitCode == 0;
    synthOutput = r.output;
    reference = new Json(Json::parseFile(blendmap::test::sourceDir() + "/tests/data/worked_example_reference.json"));
  }
  static void TearDownTestSuite() {
    delete dir;
    delete reference;
    dir = nullptr;
    reference = nullptr;
  }
  void SetUp() override {
    if (data.empty()) GTEST_SKIP() << "../shared/data is absent: skipping the worked-example regression test";
    ASSERT_TRUE(synthOk) << synthOutput;
  }

  static inline std::string data;
  static inline blendmap::test::TempDir* dir = nullptr;
  static inline Json* reference = nullptr;
  static inline bool synthOk = false;
  static inline std::string synthOutput;
};

// Reads a PC2 file with code of its own (not core's reader): header, then float32 xyz per point per sample.
struct Pc2 {
  int32_t points = 0, samples = 0;
  std::vector<float> xyz;
};
Pc2 readPc2(const std::string& path) {
  Pc2 p;
  std::ifstream in(path, std::ios::binary);
  char header[32];
  in.read(header, 32);
  std::memcpy(&p.points, header + 16, 4);
  std::memcpy(&p.samples, header + 28, 4);
  p.xyz.resize(size_t(p.points) * size_t(p.samples) * 3);
  in.read(reinterpret_cast<char*>(p.xyz.data()), std::streamsize(p.xyz.size() * sizeof(float)));
  return p;
}

}  // namespace

TEST_P(WorkedExample, OutputsMatchThoseBeforeTheLayeredArchitecture) {
  const std::string solver = GetParam();
  const Json& ref = *reference->find("solvers")->find(solver);
  const std::string out = dir->str("out-" + solver);
  // The reference predates the take-relative cost scale and the global solve's regularisation (issue 11): method.md's
  // rig scale and `--global-reg off` are those solves, unchanged. (The defaults on this take are checked by
  // real_data_test.cpp against the baseline.)
  const std::string extra = std::string(" --cost-scale rig") + (solver == "global" ? " --global-reg off" : "");
  auto r = runCli("retarget --rig '" + data + "/ict-facekit' --take '" + dir->str("take/markers.csv") + "' --map '" +
                  dir->str("take/map.csv") + "' --truth '" + dir->str("take/truth.pc2") + "' --solver " + solver +
                  extra + " --out '" + out + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;

  // Labels: byte-identical.
  auto sha = runCommand("sha256sum '" + out + "/labels.csv'");
  ASSERT_EQ(sha.exitCode, 0) << sha.output;
  EXPECT_EQ(sha.output.substr(0, 64), ref.find("labels_sha256")->asString()) << "labels.csv differs from af50039's";

  // Mesh: per-frame sums (rig units) and sums of squares within float rounding of 26,719 float32 coordinates.
  const Pc2 mesh = readPc2(out + "/mesh.pc2");
  ASSERT_EQ(mesh.points, int(ref.find("mesh_points")->asNumber()));
  ASSERT_EQ(mesh.samples, int(ref.find("mesh_samples")->asNumber()));
  const auto& sums = ref.find("mesh_frame_sum")->asArray();
  const auto& sumsq = ref.find("mesh_frame_sumsq")->asArray();
  double worstSum = 0, worstSq = 0;
  for (int f = 0; f < mesh.samples; ++f)
    for (int c = 0; c < 3; ++c) {
      double s = 0, q = 0;
      for (int v = 0; v < mesh.points; ++v) {
        const double x = mesh.xyz[(size_t(f) * mesh.points + v) * 3 + c];
        s += x;
        q += x * x;
      }
      const double rs = sums[f].asArray()[c].asNumber(), rq = sumsq[f].asArray()[c].asNumber();
      worstSum = std::max(worstSum, std::abs(s - rs));
      worstSq = std::max(worstSq, std::abs(q - rq) / std::max(1.0, std::abs(rq)));
    }
  EXPECT_LT(worstSum, 0.05) << "a frame's coordinate sum moved by more than float rounding";
  EXPECT_LT(worstSq, 1e-6) << "a frame's sum of squares moved by more than float rounding";

  // Metrics: the same numbers (the report writes 9 significant digits).
  const Json report = Json::parseFile(out + "/report.json");
  for (const auto& [key, value] : ref.find("metrics")->asObject()) {
    const Json* now = report.find("metrics")->find(key);
    ASSERT_TRUE(now != nullptr && now->isNumber()) << "metrics." << key << " is missing";
    EXPECT_NEAR(now->asNumber(), value.asNumber(), 1e-6 * std::max(1.0, std::abs(value.asNumber()))) << key;
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, WorkedExample, ::testing::Values("bp", "independent", "global"));
