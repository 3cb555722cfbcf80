// The plain double-precision reference (core/retarget/reference_solver.h, blendmap-bench's baseline) against the
// engine (PatchCostModel + BpSolver with every speed option on): the same algorithm, so the same labels up to float
// rounding and the same energies to float precision, on a synthetic rig driven through a noisy take with missing
// samples, frame after frame.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/mesh/mesh_topology.h"
#include "core/model/feature_graph.h"
#include "core/model/patch_costs.h"
#include "core/retarget/reference_solver.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "support/grid_rig.h"

namespace blendmap::core {
namespace {

TEST(ReferenceSolver, ReachesTheEngineLabelsAndEnergies) {
  test::GridRigOptions o;
  o.rows = o.cols = 24;
  o.poses = 10;
  const Rig rig = test::makeGridRig(o);
  const std::vector<int> fv = test::gridLattice(o, 3);
  const MeshTopology topo = buildMeshTopology(rig);
  const FeatureGraph graph = buildFeatureGraph(rig, topo, fv);
  const PatchCostModel model(rig, fv, graph);
  ReferenceSolver reference(rig, fv, graph);
  BpOptions bp;
  BpSolver engine(model.labels(), graph, bp);
  const int L = model.labels().size(), F = static_cast<int>(fv.size());
  test::Rng rng(31);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.numPoses());
  std::vector<int> prevE, prevR, te;
  std::vector<float> unary(static_cast<size_t>(F) * L);
  long same = 0, total = 0;
  double worstUnary = 0.0, eE = 0.0, eR = 0.0;
  for (int f = 0; f < 40; ++f) {
    // Smoothly wandering weights, noise and a few missing samples.
    for (int p = 0; p < rig.numPoses(); ++p) w[p] = std::clamp(w[p] + rng.uniform(-0.15, 0.15), 0.0, 1.0);
    const Eigen::MatrixXd mesh = rig.evaluate(w);
    Eigen::MatrixXd disp(F, 3);
    for (int i = 0; i < F; ++i) {
      disp.row(i) = mesh.row(fv[i]) - rig.neutral.row(fv[i]);
      for (int k = 0; k < 3; ++k) disp(i, k) += 0.02 * rng.normal();
      if (f > 0 && rng.uniform() < 0.03) disp.row(i).setConstant(NAN);
    }
    const FrameProjection pr = model.project(disp);
    model.unary(pr, unary.data());
    const std::vector<double> ru = reference.unary(disp);
    for (size_t k = 0; k < unary.size(); ++k)
      worstUnary = std::max(worstUnary, std::fabs(unary[k] - ru[k]) / (1.0 + std::fabs(ru[k])));
    engine.solveFrame(unary.data(), prevE, 0.1, 0.1, te);
    const ReferenceFrame rf = reference.solveFrame(disp, prevR, 0.1, 0.1, bp);
    for (int i = 0; i < F; ++i) same += te[i] == rf.labels[i];
    total += F;
    eE += frameEnergy(model.labels(), graph, unary.data(), te, prevE, 0.1, 0.1).total();
    eR += rf.energy;
    prevE = te;
    prevR = rf.labels;
  }
  std::printf("[ reference ] %ld of %ld labels equal, energy engine / reference %.7f, worst unary difference %.2g\n",
              same, total, eE / eR, worstUnary);
  EXPECT_LT(worstUnary, 1e-4);
  EXPECT_GE(static_cast<double>(same) / total, 0.98);
  EXPECT_NEAR(eE / eR, 1.0, 1e-3);
}

}  // namespace
}  // namespace blendmap::core
