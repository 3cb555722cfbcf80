// The engine on real data: ICT-FaceKit driven by the real Live Link Face recording (../shared/data), through the
// CLI exactly as a user runs it. Skips with a message when the data folder is absent; runs whenever it is present.

#include <gtest/gtest.h>

#include "core/util/json.h"
#include "support/test_support.h"

using blendmap::core::Json;
using blendmap::test::runCli;

namespace {

class IctLiveLink : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data = blendmap::test::sharedDataDir();
    if (data.empty()) return;
    dir = new blendmap::test::TempDir("blendmap-ict");
    auto r = blendmap::test::synthWorkedExample(data, dir->str("take"));
    synthOk = r.exitCode == 0;
    synthOutput = r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  void SetUp() override {
    if (data.empty()) GTEST_SKIP() << "../shared/data is absent: skipping the ICT-FaceKit + Live Link tests";
    ASSERT_TRUE(synthOk) << synthOutput;
  }
  static Json solve(const std::string& solver) {
    const std::string out = dir->str("out-" + solver);
    auto r = runCli("retarget --rig '" + data + "/ict-facekit' --take '" + dir->str("take/markers.csv") + "' --map '" +
                    dir->str("take/map.csv") + "' --truth '" + dir->str("take/truth.pc2") + "' --solver " + solver +
                    " --out '" + out + "' --quiet");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return Json::parseFile(out + "/report.json");
  }
  static double metric(const Json& report, const char* key) { return report.find("metrics")->find(key)->asNumber(); }

  static inline std::string data;
  static inline blendmap::test::TempDir* dir = nullptr;
  static inline bool synthOk = false;
  static inline std::string synthOutput;
};

}  // namespace

TEST_F(IctLiveLink, BpIsSmootherThanTheBaselineAtEqualError) {
  const Json independent = solve("independent");
  const Json bp = solve("bp");
  const double flipsI = metric(independent, "label_flips"), flipsB = metric(bp, "label_flips");
  const double posesI = metric(independent, "poses_per_frame"), posesB = metric(bp, "poses_per_frame");
  const double rmsI = metric(independent, "dense_rms"), rmsB = metric(bp, "dense_rms");
  RecordProperty("independent_flips", std::to_string(flipsI));
  RecordProperty("bp_flips", std::to_string(flipsB));
  RecordProperty("independent_poses_per_frame", std::to_string(posesI));
  RecordProperty("bp_poses_per_frame", std::to_string(posesB));
  RecordProperty("dense_rms_ratio_bp_over_independent", std::to_string(rmsB / rmsI));
  std::cout << "ICT + Live Link: flips " << flipsI << " -> " << flipsB << ", poses/frame " << posesI << " -> " << posesB
            << ", dense RMS " << rmsI << " -> " << rmsB << " cm\n";
  // Issue 11's bar for the defaults: smooth (at most 0.2x the flips), but not collapsed onto one set (between 0.25x
  // and 0.6x the poses per frame).
  EXPECT_LE(flipsB, 0.2 * flipsI) << "BP must flip at most 0.2x the baseline's labels";
  EXPECT_LE(posesB, 0.6 * posesI) << "BP must use at most 0.6x the baseline's poses per frame";
  EXPECT_GE(posesB, 0.25 * posesI) << "BP must not collapse onto a few sets (at least 0.25x the baseline's poses)";
  EXPECT_LE(rmsB, 1.05 * rmsI) << "BP's dense RMS must be no worse than 1.05x the baseline's";
  // Both beat doing nothing, and the take really was 358 frames of 100 markers on the 1596-label problem.
  EXPECT_LT(rmsB, metric(bp, "dense_rms_do_nothing"));
  EXPECT_EQ(bp.find("frames")->asNumber(), 358);
  EXPECT_EQ(bp.find("features")->asNumber(), 100);
  EXPECT_EQ(bp.find("labels")->asNumber(), 1596);
  // The folder loaded as shipped: 26,719 vertices, neutral + 57 poses.
  EXPECT_EQ(bp.find("vertices")->asNumber(), 26719);
  EXPECT_EQ(bp.find("poses")->asNumber(), 57);
}
