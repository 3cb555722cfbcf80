// Stable markers chosen from the take (stable_markers.h, issue 11). The scene: a rig whose block A never moves under
// its poses (method.md's choice picks it) and whose block B barely moves, and a performer who, unlike the rig, moves
// block A (a raised brow) and holds block B rigid with the skull, under per-frame head motion. The take's rigid
// cluster must be block B, Auto must prefer it, and on a take made on the rig Auto must keep the rig's choice.
// Oracles: the blocks are known by construction; rigidity is checked against pair distances written out.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "core/align/stable_markers.h"
#include "support/grid_rig.h"

namespace blendmap::core {
namespace {

struct StableScene {
  test::GridRigOptions options;
  Rig rig;
  std::vector<int> markerVertices;
  std::set<int> blockA, blockB;  ///< take marker indices
};

StableScene stableScene() {
  StableScene s;
  s.options.seed = 4;
  s.rig = test::makeGridRig(s.options);
  auto inA = [](int r, int c) { return r >= 14 && c <= 6; };
  auto inB = [](int r, int c) { return r <= 4 && c >= 13; };
  for (auto& d : s.rig.deltas)
    for (int r = 0; r < s.options.rows; ++r)
      for (int c = 0; c < s.options.cols; ++c) {
        if (inA(r, c)) d.row(test::gridVertex(s.options, r, c)).setZero();
        if (inB(r, c)) d.row(test::gridVertex(s.options, r, c)) *= 0.1;
      }
  auto add = [&](int r, int c) {
    const int m = static_cast<int>(s.markerVertices.size());
    s.markerVertices.push_back(test::gridVertex(s.options, r, c));
    if (inA(r, c)) s.blockA.insert(m);
    if (inB(r, c)) s.blockB.insert(m);
  };
  for (auto [r, c] : std::vector<std::pair<int, int>>{{15, 1}, {15, 4}, {17, 2}, {17, 6}, {19, 0}, {19, 3}, {19, 6}})
    add(r, c);
  for (auto [r, c] :
       std::vector<std::pair<int, int>>{{1, 13}, {1, 16}, {1, 19}, {3, 14}, {3, 18}, {4, 13}, {4, 16}, {2, 17}})
    add(r, c);
  for (int r : {6, 9, 12})
    for (int c : {2, 6, 10, 14, 17}) add(r, c);
  for (int c : {9, 12, 15, 18}) add(15, c);
  return s;
}

// Per-frame rig expression (smooth weights), then the performer's own motion of block A (when `actorMovesA`), then a
// head motion. Block B is held at the neutral when `actorMovesA` (the performer's skull), else it follows the rig.
Take stableTake(const StableScene& s, bool actorMovesA) {
  Take take;
  take.source = "stable";
  const int nm = static_cast<int>(s.markerVertices.size());
  for (int m = 0; m < nm; ++m) take.markerNames.push_back("m" + std::to_string(m));
  for (int f = 0; f < 120; ++f) {
    Eigen::VectorXd w(s.rig.numPoses());
    for (int p = 0; p < s.rig.numPoses(); ++p) w[p] = 0.25 * (1 - std::cos(0.07 * f + p));
    const Eigen::MatrixXd mesh = s.rig.evaluate(w);
    Eigen::MatrixXd X(nm, 3);
    for (int m = 0; m < nm; ++m) {
      X.row(m) = mesh.row(s.markerVertices[m]);
      if (actorMovesA && s.blockA.count(m)) X(m, 1) += 0.6 * std::sin(0.11 * f + 0.5 * m);
      if (actorMovesA && s.blockB.count(m)) X.row(m) = s.rig.neutral.row(s.markerVertices[m]);
    }
    Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
    H.linear() =
        Eigen::AngleAxisd(0.2 * std::sin(0.05 * f), Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    H.translation() = Eigen::Vector3d(std::sin(0.03 * f), 0.5, -std::cos(0.04 * f));
    take.positions.push_back((X * H.linear().transpose()).rowwise() + H.translation().transpose());
    take.frameNumbers.push_back(f);
  }
  return take;
}

TEST(StableMarkers, TheTakesRigidClusterIsTheBlockThePerformerHoldsStill) {
  const StableScene s = stableScene();
  const Take take = stableTake(s, true);
  const std::vector<bool> excluded(s.markerVertices.size(), false);
  StableMarkerOptions o;
  o.choice = StableChoice::Rig;
  const StableMarkerChoice rig = chooseStableMarkers(take, s.rig, s.markerVertices, excluded, 1.0, o);
  EXPECT_EQ(std::set<int>(rig.markers.begin(), rig.markers.end()), s.blockA) << rig.reason;
  EXPECT_EQ(rig.used, StableChoice::Rig);

  o.choice = StableChoice::Auto;
  const StableMarkerChoice autoChoice = chooseStableMarkers(take, s.rig, s.markerVertices, excluded, 1.0, o);
  EXPECT_EQ(autoChoice.used, StableChoice::Take) << autoChoice.reason;
  ASSERT_GE(autoChoice.markers.size(), 4u);
  for (int m : autoChoice.markers) EXPECT_TRUE(s.blockB.count(m)) << "m" << m << " is not in the rigid block";
  EXPECT_LT(autoChoice.takeRigidity, 1e-9) << "block B is exactly rigid";
  EXPECT_GT(autoChoice.rigRigidity, 0.05) << "block A moves";
  EXPECT_NE(autoChoice.reason.find("rigid cluster"), std::string::npos) << autoChoice.reason;
  EXPECT_EQ(autoChoice.rigMarkers, rig.markers);

  // Held-out markers never enter: exclude block B and the take's choice cannot be it.
  std::vector<bool> noB = excluded;
  for (int m : s.blockB) noB[m] = true;
  const StableMarkerChoice withoutB = chooseStableMarkers(take, s.rig, s.markerVertices, noB, 1.0, o);
  for (int m : withoutB.markers) EXPECT_FALSE(s.blockB.count(m));
}

TEST(StableMarkers, AutoKeepsTheRigsChoiceOnATakeMadeOnTheRig) {
  const StableScene s = stableScene();
  const Take take = stableTake(s, false);
  const std::vector<bool> excluded(s.markerVertices.size(), false);
  const StableMarkerChoice c = chooseStableMarkers(take, s.rig, s.markerVertices, excluded, 1.0);
  EXPECT_EQ(c.used, StableChoice::Rig) << c.reason;
  EXPECT_EQ(std::set<int>(c.markers.begin(), c.markers.end()), s.blockA);
  EXPECT_LT(c.rigRigidity, 1e-9) << "the rig's block A is rigid on a take made on the rig";
  // Forced, the take's cluster is used whatever the numbers say.
  StableMarkerOptions o;
  o.choice = StableChoice::Take;
  EXPECT_EQ(chooseStableMarkers(take, s.rig, s.markerVertices, excluded, 1.0, o).used, StableChoice::Take);
}

TEST(StableMarkers, RigidityIsTheRmsOfPairDistanceDeviationsWrittenOut) {
  const StableScene s = stableScene();
  const Take take = stableTake(s, true);
  const std::vector<int> set = {0, 3, 9, 20};
  double sum = 0;
  int pairs = 0;
  for (size_t i = 0; i < set.size(); ++i)
    for (size_t j = i + 1; j < set.size(); ++j) {
      std::vector<double> d;
      for (int f = 0; f < take.numFrames(); ++f)
        d.push_back((take.positions[f].row(set[i]) - take.positions[f].row(set[j])).norm());
      double mean = 0, var = 0;
      for (double x : d) mean += x / d.size();
      for (double x : d) var += (x - mean) * (x - mean) / d.size();
      sum += var;
      ++pairs;
    }
  EXPECT_NEAR(markerSetRigidity(take, set), std::sqrt(sum / pairs), 1e-9);
  Eigen::MatrixXd line(4, 3);
  line << 0, 0, 0, 1, 1, 1, 2, 2, 2, 5, 5, 5;
  EXPECT_NEAR(pointSpread(line), 0.0, 1e-12) << "collinear points cannot fix a rotation";
  Eigen::MatrixXd square(4, 3);
  square << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  EXPECT_NEAR(pointSpread(square), 1.0, 1e-12);
}

}  // namespace
}  // namespace blendmap::core
