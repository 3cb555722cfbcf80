// Blender: phi is a partition of unity (identical feature weights everywhere reproduce Rig::evaluate), and geodesic
// blending does not leak across a slit in the mesh the way Euclidean blending does.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/blend/blender.h"
#include "core/mesh/mesh_topology.h"
#include "core/model/label_set.h"
#include "support/grid_rig.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

std::vector<int> latticeFeatures(const test::GridRigOptions& o, const std::vector<int>& rows,
                                 const std::vector<int>& cols) {
  std::vector<int> fv;
  for (int r : rows)
    for (int c : cols) fv.push_back(test::gridVertex(o, r, c));
  return fv;
}

FeatureWeights uniformWeights(int numFeatures, int label, float wa, float wb) {
  FeatureWeights w;
  w.labels.assign(numFeatures, label);
  w.wa.assign(numFeatures, wa);
  w.wb.assign(numFeatures, wb);
  return w;
}

// The grid with a slit: the faces between columns 9 and 10 are removed on rows 0..14, so the two sides are 1 cell
// apart in space but only connected around the slit's end at row 15.
Rig slitRig(const test::GridRigOptions& o) {
  Rig rig = test::makeGridRig(o);
  rig.faceOffsets = {0};
  rig.faceIndices.clear();
  for (int r = 0; r + 1 < o.rows; ++r)
    for (int c = 0; c + 1 < o.cols; ++c) {
      if (c == 9 && r < 15) continue;
      for (int v : {test::gridVertex(o, r, c), test::gridVertex(o, r, c + 1), test::gridVertex(o, r + 1, c + 1),
                    test::gridVertex(o, r + 1, c)})
        rig.faceIndices.push_back(v);
      rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
    }
  return rig;
}

TEST(Blender, IdenticalWeightsReproduceTheRig) {
  test::GridRigOptions o;
  o.poses = 5;
  for (const Rig& rig : {test::makeGridRig(o), slitRig(o)}) {
    const MeshTopology topo = buildMeshTopology(rig);
    const LabelSet labels(rig.numPoses());
    const std::vector<int> fv = latticeFeatures(o, {1, 5, 9, 13, 17}, {2, 6, 10, 14, 18});
    for (bool geodesic : {true, false})
      for (bool ownVertex : {false, true})
        for (int K : {1, 4, 8}) {
          BlendOptions bo;
          bo.geodesic = geodesic;
          bo.ownVertex = ownVertex;
          bo.maxFeatures = K;
          const Blender blender(rig, topo, fv, bo);
          for (auto [a, b, wa, wb] : std::vector<std::tuple<int, int, float, float>>{
                   {0, 1, 0.3f, 0.5f}, {2, 4, 1.0f, 0.0f}, {1, 3, 0.0f, 0.0f}, {0, 4, 0.7f, 0.3f}}) {
            const int label = labels.index(a, b);
            const FeatureWeights w = uniformWeights(static_cast<int>(fv.size()), label, wa, wb);
            Eigen::MatrixXd out;
            blender.blend(labels, w, out);
            Eigen::VectorXd global = Eigen::VectorXd::Zero(rig.numPoses());
            global[a] = wa;
            global[b] = wb;
            const Eigen::MatrixXd expected = rig.evaluate(global);
            ASSERT_EQ(out.rows(), rig.numVertices());
            EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-6)
                << "geodesic " << geodesic << " own " << ownVertex << " K " << K;
            // The weight fields are constant, and the blended subset equals the blended mesh.
            const Eigen::VectorXf fa = blender.poseWeightField(labels, w, a);
            EXPECT_LT((fa.array() - wa).abs().maxCoeff(), 1e-6);
            const Eigen::VectorXf fc =
                blender.poseWeightField(labels, w, (b + 1) % rig.numPoses() == a ? 3 : (b + 1) % rig.numPoses());
            EXPECT_LT(fc.cwiseAbs().maxCoeff(), 1e-12);
            const Eigen::VectorXd mean = blender.meanPoseWeights(labels, w);
            EXPECT_NEAR(mean[a], wa, 1e-6);
            EXPECT_NEAR(mean[b], wb, 1e-6);
            const std::vector<int> some = {0, 37, 211, rig.numVertices() - 1};
            const Eigen::MatrixXd part = blender.blendVertices(labels, w, some);
            for (size_t k = 0; k < some.size(); ++k)
              EXPECT_LT((part.row(static_cast<Eigen::Index>(k)) - out.row(some[k])).norm(), 1e-9);
          }
        }
  }
}

TEST(Blender, DenseModeGivesFeatureVerticesTheirOwnWeights) {
  test::GridRigOptions o;
  o.poses = 4;
  const Rig rig = test::makeGridRig(o);
  const MeshTopology topo = buildMeshTopology(rig);
  const LabelSet labels(rig.numPoses());
  std::vector<int> fv(rig.numVertices());
  for (int v = 0; v < rig.numVertices(); ++v) fv[v] = v;
  BlendOptions bo;
  bo.ownVertex = true;
  const Blender blender(rig, topo, fv, bo);
  test::Rng rng(2);
  FeatureWeights w;
  for (int v = 0; v < rig.numVertices(); ++v) {
    w.labels.push_back(rng.integer(0, labels.size() - 1));
    w.wa.push_back(static_cast<float>(rng.uniform()));
    w.wb.push_back(static_cast<float>(rng.uniform()));
  }
  Eigen::MatrixXd out;
  blender.blend(labels, w, out);
  for (int v = 0; v < rig.numVertices(); ++v) {
    const int a = labels.poseA(w.labels[v]), b = labels.poseB(w.labels[v]);
    const Eigen::RowVector3d expected =
        rig.neutral.row(v) + w.wa[v] * rig.deltas[a].row(v) + w.wb[v] * rig.deltas[b].row(v);
    EXPECT_LT((out.row(v) - expected).norm(), 1e-6) << v;
    EXPECT_EQ(blender.dominantFeature(v), v);
  }
}

TEST(Blender, GeodesicBlendingDoesNotCrossASlit) {
  test::GridRigOptions o;
  o.poses = 3;
  const Rig rig = slitRig(o);
  const MeshTopology topo = buildMeshTopology(rig);
  const LabelSet labels(rig.numPoses());
  const std::vector<int> rows = {2, 5, 8, 11, 14, 17}, cols = {2, 5, 8, 11, 14, 17};
  const std::vector<int> fv = latticeFeatures(o, rows, cols);
  // Features left of the slit use pose 0 fully, all others pose 1.
  FeatureWeights w;
  for (size_t i = 0; i < fv.size(); ++i) {
    const int c = fv[i] % o.cols;
    const bool left = c <= 9;
    w.labels.push_back(labels.index(left ? 0 : 1, 2));
    w.wa.push_back(1.0f);
    w.wb.push_back(0.0f);
  }
  BlendOptions geo, euc;
  euc.geodesic = false;
  const Blender g(rig, topo, fv, geo), e(rig, topo, fv, euc);
  const Eigen::VectorXf g0 = g.poseWeightField(labels, w, 0), e0 = e.poseWeightField(labels, w, 0);
  const Eigen::VectorXf g1 = g.poseWeightField(labels, w, 1);
  double worstLeakGeo = 0, leastLeakEuc = 1;
  // Sigma = the feature spacing (3 cells), cut-off 3 sigma = 9 cells. From (r, 10) on the right edge of the slit, the
  // nearest left feature along mesh edges is reached around the slit's end: (15 - r) + 1 + 2 = 18 - r cells, beyond
  // the cut-off for r <= 8, although it is only 2 cells away in space.
  for (int r = 1; r <= 12; ++r) {
    const int right = test::gridVertex(o, r, 10), leftSide = test::gridVertex(o, r, 9);
    EXPECT_GT(g0[leftSide], 0.9f) << "row " << r;
    EXPECT_LT(g0[right], e0[right]) << "row " << r;
    if (r > 8) continue;
    worstLeakGeo = std::max(worstLeakGeo, static_cast<double>(g0[right]));
    leastLeakEuc = std::min(leastLeakEuc, static_cast<double>(e0[right]));
    EXPECT_NEAR(g0[right] + g1[right], 1.0f, 1e-6f);  // still a partition of unity
  }
  std::printf("[ slit ] pose-0 weight on the far side of the slit: geodesic <= %.3g, Euclidean >= %.3g\n", worstLeakGeo,
              leastLeakEuc);
  EXPECT_EQ(worstLeakGeo, 0.0);
  EXPECT_GT(leastLeakEuc, 0.05);
  // Above the slit's end the two sides are connected, and geodesic blending mixes them there too.
  const int above = test::gridVertex(o, 17, 10);
  EXPECT_GT(g0[above], 0.05f);
}

}  // namespace
}  // namespace blendmap::core
