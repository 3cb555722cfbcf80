// The blend-aware refit lowers the blended mesh's error at the markers it fits (its objective starts at the per-patch
// weights, so with no neighbour term the marker error cannot rise), keeps weights in [0, 1] and leaves the pose sets
// alone; consensus blending moves parts of the mesh without features by the sets' poses.

#include <gtest/gtest.h>

#include <cmath>

#include "core/pipeline/evaluation.h"
#include "core/retarget/retargeter.h"
#include "support/test_support.h"

using namespace blendmap::core;

namespace {

// A 14 x 14 sheet with six smooth bumps as poses, plus a separate 2-vertex "tooth" component moved by pose 0.
Rig sheetRig() {
  Rig rig;
  rig.source = "sheet";
  const int n = 14, nv = n * n + 3;
  rig.neutral.resize(nv, 3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      rig.neutral.row(r * n + c) << c, r, 0.03 * ((r - 6.5) * (r - 6.5) + (c - 6.5) * (c - 6.5));
  rig.neutral.row(n * n) << 6, 6, -3;
  rig.neutral.row(n * n + 1) << 7, 6, -3;
  rig.neutral.row(n * n + 2) << 6.5, 7, -3;
  for (int r = 0; r + 1 < n; ++r)
    for (int c = 0; c + 1 < n; ++c) {
      for (int v : {r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c}) rig.faceIndices.push_back(v);
      rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
    }
  for (int v : {n * n, n * n + 1, n * n + 2}) rig.faceIndices.push_back(v);
  rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
  const double cr[6] = {3, 3, 10, 10, 6.5, 6.5}, cc[6] = {3, 10, 3, 10, 6.5, 2};
  for (int p = 0; p < 6; ++p) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nv, 3);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const double g = std::exp(-((r - cr[p]) * (r - cr[p]) + (c - cc[p]) * (c - cc[p])) / 18.0);
        d.row(r * n + c) << 0.3 * g * (p % 3 == 0), 0.3 * g * (p % 3 == 1), g;
      }
    if (p == 0) d.bottomRows(3).col(1).setConstant(-1.0);
    rig.poseNames.push_back("pose" + std::to_string(p));
    rig.deltas.push_back(d);
  }
  return rig;
}

Take sheetTake(const Rig& rig, std::vector<int>& vertices) {
  Take take;
  take.source = "sheet take";
  for (int r = 1; r < 14; r += 3)
    for (int c = 1; c < 14; c += 3) {
      vertices.push_back(r * 14 + c);
      take.markerNames.push_back("m" + std::to_string(vertices.size()));
    }
  for (int f = 0; f < 12; ++f) {
    Eigen::VectorXd w(6);
    w << 0.6 * std::sin(0.3 * f) * std::sin(0.3 * f), 0.4, 0.2 + 0.05 * f, 0.3, 0.5 * (f > 3), 0.1;
    if (f == 0) w.setZero();
    const Eigen::MatrixXd mesh = rig.evaluate(w);
    Eigen::MatrixXd P(vertices.size(), 3);
    for (size_t m = 0; m < vertices.size(); ++m) P.row(m) = mesh.row(vertices[m]);
    take.positions.push_back(P);
    take.frameNumbers.push_back(f);
  }
  return take;
}

TEST(BlendRefit, LowersMarkerErrorKeepsSetsAndBounds) {
  const Rig rig = sheetRig();
  std::vector<int> vertices;
  const Take take = sheetTake(rig, vertices);
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  for (SetBlendMode mode : {SetBlendMode::Partition, SetBlendMode::PerPose}) {
    setup.poseBlend.mode = mode;
    Retargeter r(blendmap::test::shared(rig), blendmap::test::shared(take), vertices, setup);
    SolveParams p;
    p.solver = SolverKind::PoseSets;
    p.sets.setSize = 3;
    p.sets.candidatePoses = 5;
    const TakeSolution plain = r.solve(p);
    p.refit.enabled = true;
    p.refit.regularisation = 0.01;
    const TakeSolution refit = r.solve(p);
    const Evaluation e0 = evaluate(r, plain, nullptr), e1 = evaluate(r, refit, nullptr);
    EXPECT_LE(e1.metrics.markerRms, e0.metrics.markerRms * (1 + 1e-6) + 1e-9);
    for (int f = 0; f < r.numFrames(); ++f) {
      for (int i = 0; i < r.numFeatures(); ++i)
        EXPECT_EQ(std::get<PoseSetFrame>(plain.frames[f]).sets.mask(i),
                  std::get<PoseSetFrame>(refit.frames[f]).sets.mask(i));
      for (float w : std::get<PoseSetFrame>(refit.frames[f]).sets.weights) EXPECT_TRUE(w >= 0.0f && w <= 1.0f);
    }
  }
}

TEST(BlendRefit, TemporalTermHoldsTheWeightsOfKeptPoses) {
  const Rig rig = sheetRig();
  std::vector<int> vertices;
  const Take take = sheetTake(rig, vertices);
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  Retargeter r(blendmap::test::shared(rig), blendmap::test::shared(take), vertices, setup);
  SolveParams p;
  p.solver = SolverKind::PoseSets;
  p.sets.setSize = 3;
  p.sets.candidatePoses = 5;
  p.kt = 10.0;  // sets rarely change
  p.refit.enabled = true;
  p.refit.temporal = 1e7;
  const TakeSolution s = r.solve(p);
  int kept = 0;
  for (int f = 2; f < r.numFrames(); ++f)
    for (int i = 0; i < r.numFeatures(); ++i) {
      if (std::get<PoseSetFrame>(s.frames[f]).sets.mask(i) != std::get<PoseSetFrame>(s.frames[f - 1]).sets.mask(i))
        continue;
      for (int q = 0; q < 3; ++q)
        EXPECT_NEAR(std::get<PoseSetFrame>(s.frames[f]).sets.weights[3 * i + q],
                    std::get<PoseSetFrame>(s.frames[f - 1]).sets.weights[3 * i + q], 1e-3);
      ++kept;
    }
  EXPECT_GT(kept, 0);
}

TEST(PoseSetBlender, ConsensusMovesPartsWithoutFeatures) {
  const Rig rig = sheetRig();
  std::vector<int> vertices;
  const Take take = sheetTake(rig, vertices);
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  setup.poseBlend.consensusOffSurface = true;
  Retargeter r(blendmap::test::shared(rig), blendmap::test::shared(take), vertices, setup);
  const int tooth = 14 * 14;
  EXPECT_TRUE(r.poseSetBlender().offSurface(tooth));
  EXPECT_FALSE(r.poseSetBlender().offSurface(vertices[3]));
  // One set {pose0, pose1} everywhere with pose 0 at 0.5: the tooth moves by 0.5 delta_0 exactly.
  PoseSetWeights sets;
  sets.k = 2;
  for (int i = 0; i < r.numFeatures(); ++i) {
    sets.poses.push_back(0), sets.poses.push_back(1);
    sets.weights.push_back(0.5f), sets.weights.push_back(0.2f);
  }
  Eigen::MatrixXd mesh;
  r.poseSetBlender().blend(sets, mesh);
  EXPECT_NEAR(mesh(tooth, 1) - rig.neutral(tooth, 1), -0.5, 1e-6);
  const Eigen::VectorXd c = r.poseSetBlender().consensus(sets);
  EXPECT_NEAR(c[0], 0.5, 1e-6);
  EXPECT_NEAR(c[1], 0.2, 1e-6);
  EXPECT_EQ(c[2], 0.0);
}

}  // namespace
