// Real data through the new commands (../shared/data; skips with a message when absent, runs when present):
//  - fit-map reproduces the committed AnimFace -> ICT-FaceKit map from its committed landmark list;
//  - the global solver on ICT-FaceKit + Live Link is far more accurate than doing nothing and reports no labels;
//  - an AnimFace take retargets through the committed map with held-out markers, for BP and global.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/util/json.h"
#include "support/test_support.h"

using blendmap::core::Json;
using blendmap::test::runCli;

namespace {
using blendmap::test::slurp;

class RealDataMap : public ::testing::Test {
 protected:
  void SetUp() override {
    data = blendmap::test::sharedDataDir();
    if (data.empty()) GTEST_SKIP() << "../shared/data is absent: skipping the AnimFace / ICT-FaceKit map tests";
  }
  std::string data;
};

TEST_F(RealDataMap, FitMapReproducesTheCommittedMap) {
  blendmap::test::TempDir dir("blendmap-fitmap");
  const std::string src = blendmap::test::sourceDir();
  auto r = runCli("fit-map --rig '" + data + "/ict-facekit' --take '" + data + "/animface/JawMoCap.ma' --landmarks '" +
                  src + "/assets/maps/animface_ict_landmarks.csv' --landmark-json '" + data +
                  "/ict-facekit/vertex_indices.json' --candidates 0-6705 --refine 3 --quiet --out '" +
                  dir.str("map.csv") + "' --overlay '" + dir.str("overlay.png") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(slurp(dir.str("map.csv")), slurp(src + "/assets/maps/animface_ict.csv"))
      << "the committed map is not what the documented fit-map command makes";
  EXPECT_GT(slurp(dir.str("overlay.png")).size(), 1000u);
}

TEST_F(RealDataMap, GlobalSolverOnIctLiveLinkAndAnimFaceHoldout) {
  blendmap::test::TempDir dir("blendmap-realglobal");
  const std::string src = blendmap::test::sourceDir();
  auto s = runCli("synth --rig '" + data + "/ict-facekit' --curves '" + data + "/livelink/take_60fps.csv' --out '" +
                  dir.str("take") +
                  "' --markers 100 --candidates 0-9408 --noise 0.03 --occlusion 0.01 --head-motion --unit-scale 10 "
                  "--seed 1 --quiet");
  ASSERT_EQ(s.exitCode, 0) << s.output;
  auto r = runCli("retarget --rig '" + data + "/ict-facekit' --take '" + dir.str("take/markers.csv") + "' --map '" +
                  dir.str("take/map.csv") + "' --truth '" + dir.str("take/truth.pc2") +
                  "' --solver global --global-kt 0.01 --quiet --out '" + dir.str("global") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Json rep = Json::parseFile(dir.str("global/report.json"));
  const Json& m = *rep.find("metrics");
  EXPECT_LT(m.find("dense_rms_ratio")->asNumber(), 0.2);  // method.md: about 0.12
  EXPECT_TRUE(m.find("label_flips")->isNull());
  EXPECT_GT(m.find("active_poses_per_frame")->asNumber(), 20.0);
  EXPECT_EQ(slurp(dir.str("global/labels.csv")).rfind("# solver global", 0), 0u);
  // AnimFace Eyebrows, stabilised on the nose, every 5th marker held out.
  for (const char* solver : {"bp", "global"}) {
    const std::string out = dir.str(std::string("eyebrows-") + solver);
    auto a = runCli("retarget --rig '" + data + "/ict-facekit' --take '" + data +
                    "/animface/EyebrowsMoCap.ma' --map '" + src +
                    "/assets/maps/animface_ict.csv' --displacement take --holdout 5 --stable "
                    "NoseTop,NoseHead,NoseHead_L,NoseHead_R --solver " +
                    solver + " --quiet --out '" + out + "'");
    ASSERT_EQ(a.exitCode, 0) << a.output;
    const Json ar = Json::parseFile(out + "/report.json");
    EXPECT_EQ(ar.find("features")->asNumber(), 33);  // 41 markers, 8 held out
    const double h = ar.find("metrics")->find("heldout_marker_rms")->asNumber();
    EXPECT_GT(h, 0.0);
    EXPECT_LT(h, 1.0) << solver << ": held-out marker RMS in cm";
  }
}

}  // namespace
