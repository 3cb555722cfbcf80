// Split shapes (`blendmap export --split`, core/export/split_shapes.h) against an oracle that shares nothing with
// the writer: the .glb read back by tests/support/glb_playback (nlohmann::json and byte arithmetic, not tinygltf)
// and played back as a plain blendshape sum, frame by frame, against mesh.pc2.
//  - by features the playback is mesh.pc2 itself (to float rounding);
//  - by regions the playback's residual is what the file and the summary say; one region per feature re-fits to the
//    exact blend; one region for all cannot beat the rig curves (same objective, a subset of the poses);
//  - the regions are connected in the feature graph, cover every feature once and are deterministic.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/export/split_shapes.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/util/json.h"
#include "support/glb_playback.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;
using test::runCli;

class SplitShapesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = new test::TempDir("blendmap-split");
    rig = test::writeTinyRig(dir->str("rig"));
    const std::string take = test::writeTinyTake(dir->str("take.csv"), 30);
    out = dir->str("out");
    const auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --fps 30 --out '" + out + "' --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  // Exports with --split `kind` (rig unit m, so the file's metres are rig units) and plays the file back.
  static test::GlbPlayback exportSplit(const std::string& kind, std::string* printed = nullptr) {
    const std::string glb = dir->str("split-" + std::to_string(counter++) + ".glb");
    const auto r = runCli("export --from '" + out + "' --rig '" + rig + "' --format glb --rig-unit m --split " + kind +
                          " --out '" + glb + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    if (printed) *printed = r.output;
    return test::readGlbPlayback(glb);
  }
  // RMS and max over keys and the rig's moving vertices of |playback - mesh.pc2|.
  static std::pair<double, double> residual(const test::GlbPlayback& g) {
    const core::Rig obj = core::loadRig(rig);
    const std::vector<Eigen::MatrixXd> meshes = core::readPc2(out + "/mesh.pc2");
    EXPECT_EQ(g.times.size(), meshes.size());
    const std::vector<int> moving = obj.movingVertices();
    double sum = 0.0, worst = 0.0;
    for (size_t f = 0; f < meshes.size() && f < g.times.size(); ++f) {
      const Eigen::MatrixXd m = g.mesh(static_cast<int>(f));
      for (int v : moving) {
        const double d2 = (m.row(v) - meshes[f].row(v)).squaredNorm();
        sum += d2;
        worst = std::max(worst, std::sqrt(d2));
      }
    }
    return {std::sqrt(sum / (static_cast<double>(meshes.size()) * moving.size())), worst};
  }
  static double reported(const test::GlbPlayback& g, const std::string& key) {
    const nlohmann::json e = nlohmann::json::parse(g.assetExtras);
    return e.at("blendmap").at(key).get<double>();
  }
  static inline test::TempDir* dir = nullptr;
  static inline std::string rig, out;
  static inline int counter = 0;
};

TEST_F(SplitShapesTest, ByFeaturesPlaysBackAsTheBlendedMesh) {
  std::string printed;
  const test::GlbPlayback g = exportSplit("features", &printed);
  const core::Rig obj = core::loadRig(rig);
  ASSERT_FALSE(g.targets.empty());
  EXPECT_EQ(g.sparseTargets, static_cast<int>(g.targets.size())) << "every split shape is a sparse accessor";
  ASSERT_EQ(g.names.size(), g.targets.size());
  // Names are pose@marker, each pose of the rig and each marker of labels.csv.
  const std::string labels = test::slurp(out + "/labels.csv");
  std::set<std::string> poses(obj.poseNames.begin(), obj.poseNames.end());
  for (const std::string& n : g.names) {
    const size_t at = n.find('@');
    ASSERT_NE(at, std::string::npos) << n;
    EXPECT_TRUE(poses.count(n.substr(0, at))) << n;
    EXPECT_NE(labels.find("," + n.substr(at + 1) + ","), std::string::npos) << n;
  }
  // Every shape moves only where its feature's blend reaches: far fewer vertices than the rig has.
  double stored = 0.0;
  for (const Eigen::MatrixXd& t : g.targets) stored += (t.rowwise().squaredNorm().array() > 0).count();
  EXPECT_LT(stored / g.targets.size(), 0.8 * obj.numVertices());
  const auto [rms, worst] = residual(g);
  EXPECT_LT(worst, 1e-5) << "the plain sum of the split shapes must be mesh.pc2 (rig units)";
  EXPECT_LT(reported(g, "residual_max"), 1e-5);
  EXPECT_NE(printed.find("split shapes by features"), std::string::npos) << printed;
  // And the playback moves: not a file of zeros that trivially matches a still take.
  const std::vector<Eigen::MatrixXd> meshes = core::readPc2(out + "/mesh.pc2");
  EXPECT_GT((meshes[meshes.size() / 2] - obj.neutral).cwiseAbs().maxCoeff(), 0.05);
}

TEST_F(SplitShapesTest, ByRegionsReportsItsResidualHonestly) {
  std::string printed;
  const test::GlbPlayback g = exportSplit("regions:3", &printed);
  const auto [rms, worst] = residual(g);
  EXPECT_NEAR(reported(g, "residual_rms"), rms, 1e-4 * rms + 1e-7);
  EXPECT_NEAR(reported(g, "residual_max"), worst, 1e-4 * worst + 1e-7);
  EXPECT_NE(printed.find("regions:3"), std::string::npos) << printed;
  for (const std::string& n : g.names) EXPECT_NE(n.find("@region"), std::string::npos) << n;
  // One weight per (region, pose), in [0, 1].
  EXPECT_GE(g.weights.minCoeff(), -1e-7);
  EXPECT_LE(g.weights.maxCoeff(), 1.0 + 1e-7);
}

TEST_F(SplitShapesTest, OneRegionPerFeatureRefitsTheExactBlend) {
  // With every feature its own region the shapes are the features' own, and the least-squares re-fit must find
  // weights as good as the exact ones (residual ~0): the QP is checked against a solution known to exist.
  const core::Json report = core::Json::parseFile(out + "/report.json");
  const int features = static_cast<int>(report.find("features")->asNumber());
  const test::GlbPlayback g = exportSplit("regions:" + std::to_string(features));
  const auto [rms, worst] = residual(g);
  EXPECT_LT(rms, 1e-5);
}

TEST_F(SplitShapesTest, OneRegionCannotBeatTheRigCurves) {
  // regions:1 fits the rig's poses that the take uses to mesh.pc2, the rig curves fit all of them with the same
  // objective: its residual is at least curve_fit_rms (and close to it).
  const core::Json report = core::Json::parseFile(out + "/report.json");
  const double curves = report.find("metrics")->find("curve_fit_rms")->asNumber();
  const test::GlbPlayback g = exportSplit("regions:1");
  const auto [rms, worst] = residual(g);
  EXPECT_GE(rms, curves * (1 - 1e-4) - 1e-7);
  EXPECT_LT(rms, curves * 1.5 + 1e-6);
  EXPECT_GT(curves, 1e-4) << "the take must be one the rig curves cannot reproduce, or this proves nothing";
}

TEST(FeatureRegions, ConnectedCoveringAndDeterministic) {
  // Two chains of features (0-1-...-9 and 10-...-14) and a lone feature 15: three graph components.
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 9; ++i) edges.emplace_back(i, i + 1);
  for (int i = 10; i < 14; ++i) edges.emplace_back(i, i + 1);
  const core::FeatureGraph graph = core::graphFromEdges(16, edges);
  Eigen::MatrixXd positions(16, 3);
  for (int i = 0; i < 16; ++i) positions.row(i) = Eigen::RowVector3d(i < 10 ? i : i - 10, i < 10 ? 0 : 5, 0);
  for (int k : {1, 2, 3, 5, 8, 16, 40}) {
    const auto regions = core::featureRegions(graph, positions, k);
    EXPECT_EQ(static_cast<int>(regions.size()), std::min(16, std::max(3, k))) << "K = " << k;
    std::vector<int> seen(16, 0);
    for (const auto& r : regions) {
      ASSERT_FALSE(r.empty());
      for (int i : r) ++seen[i];
      // Connected: a walk along graph edges inside the region reaches all of it.
      std::set<int> inside(r.begin(), r.end()), reached = {r[0]};
      std::vector<int> stack = {r[0]};
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        for (int j : graph.neighbours[i])
          if (inside.count(j) && reached.insert(j).second) stack.push_back(j);
      }
      EXPECT_EQ(reached.size(), inside.size()) << "K = " << k << ": a region is not connected";
    }
    for (int i = 0; i < 16; ++i) EXPECT_EQ(seen[i], 1) << "feature " << i << ", K = " << k;
    EXPECT_EQ(regions, core::featureRegions(graph, positions, k));
  }
}

TEST_F(SplitShapesTest, BadInputGetsAClearErrorAndWritesNothing) {
  const std::string target = dir->str("never.glb");
  auto fails = [&](const std::string& from, const std::string& args, const std::string& needle) {
    auto r = runCli("export --from '" + from + "' --rig '" + rig + "' " + args + " --out '" + target + "'");
    EXPECT_NE(r.exitCode, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(target));
  };
  fails(out, "--format glb --split bogus", "regions[:K]");
  fails(out, "--format glb --split regions:0", "regions[:K]");
  fails(out, "--format anim --split features", "--format glb");
  // A truncated labels.csv: the error names the file and says what is wrong.
  const std::string cut = dir->str("cut");
  fs::create_directories(cut);
  for (const char* f : {"curves.csv", "report.json", "mesh.pc2"}) fs::copy_file(out + "/" + f, cut + "/" + f);
  fails(cut, "--format glb --split features", "labels.csv: missing");
  const std::string labels = test::slurp(out + "/labels.csv");
  test::spit(cut + "/labels.csv", labels.substr(0, labels.size() * 2 / 3));
  fails(cut, "--format glb --split features", "labels.csv");
  // The global solver has no pose sets.
  const std::string global = dir->str("global");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + dir->str("take.csv") +
                  "' --fps 30 --solver global --out '" + global + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  fails(global, "--format glb --split features", "global solver");
  // retarget --split without a glb to put the shapes in.
  r = runCli("retarget --rig '" + rig + "' --take '" + dir->str("take.csv") +
             "' --fps 30 --export anim --split features "
             "--out '" +
             dir->str("never-out") + "' --quiet");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("add glb to --export"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir->str("never-out")));
}

TEST(RetargetSplit, ExportsTheSplitGlbAndKeepsTheRigCurvesElsewhere) {
  test::TempDir dir("blendmap-retarget-split");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 12);
  const auto r = runCli("retarget --rig '" + rig + "' --take '" + take +
                        "' --fps 30 --rig-unit m --export glb,anim "
                        "--split features --out '" +
                        dir.str("out") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("split shapes by features"), std::string::npos) << r.output;
  const test::GlbPlayback g = test::readGlbPlayback(dir.str("out/result.glb"));
  EXPECT_EQ(g.sparseTargets, static_cast<int>(g.targets.size()));
  // The .anim keeps one curve per rig pose.
  const std::string anim = test::slurp(dir.str("out/result.anim"));
  EXPECT_EQ(anim.find('@'), std::string::npos);
}

}  // namespace
}  // namespace blendmap
