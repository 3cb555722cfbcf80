// Rig curves (core/pipeline/rig_curve_fit.h) against independent oracles: an exact blendshape sum with known weights in
// [0, 1] comes back with residual ~0; on a three-pose rig the fit matches a dense projected-gradient descent on the
// stacked least-squares problem and a brute-force grid over [0, 1]^3; and evaluate() writes the solved weights as
// the curves of a global solve (residual 0) and fitted curves for a local solve.

#include "core/pipeline/rig_curve_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/pipeline/evaluation.h"
#include "core/retarget/retargeter.h"
#include "support/grid_rig.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::vector<int> allVertices(const Rig& rig) {
  std::vector<int> v(rig.numVertices());
  for (int i = 0; i < rig.numVertices(); ++i) v[i] = i;
  return v;
}

// The residual written out over the stacked problem, sharing nothing with the fit.
double stackedSumSquares(const Rig& rig, const std::vector<int>& vertices, const Eigen::MatrixXd& mesh,
                         const Eigen::VectorXd& w) {
  double s = 0.0;
  for (int v : vertices) {
    Eigen::RowVector3d x = rig.neutral.row(v);
    for (int p = 0; p < rig.numPoses(); ++p) x += w[p] * rig.deltas[p].row(v);
    s += (x - mesh.row(v)).squaredNorm();
  }
  return s;
}

TEST(RigCurveFit, ExactBlendshapeSumGivesItsWeightsBack) {
  test::GridRigOptions o;
  o.rows = o.cols = 14;
  o.poses = 6;
  const Rig rig = test::makeGridRig(o);
  const RigCurveFit fit(rig, rig.movingVertices());
  Eigen::VectorXd truth(6);
  truth << 0.0, 0.35, 1.0, 0.72, 0.05, 0.5;
  const Eigen::MatrixXd mesh = rig.evaluate(truth);
  Eigen::VectorXd w;
  const RigCurveFitResult r = fit.fit(mesh, w);
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(w.size(), 6);
  for (int p = 0; p < 6; ++p) EXPECT_NEAR(w[p], truth[p], 1e-9) << "pose " << p;
  EXPECT_LT(std::sqrt(r.sumSquares / r.vertices), 1e-9);
  EXPECT_EQ(r.vertices, static_cast<int>(rig.movingVertices().size()));
}

// A mesh that is no blendshape sum: weights outside [0, 1] plus noise, so bounds bind and the residual is not 0.
TEST(RigCurveFit, MatchesProjectedGradientAndGridSearchOnThreePoses) {
  test::GridRigOptions o;
  o.rows = o.cols = 10;
  o.poses = 3;
  o.seed = 5;
  const Rig rig = test::makeGridRig(o);
  const std::vector<int> vertices = allVertices(rig);
  Eigen::VectorXd beyond(3);
  beyond << 1.4, -0.3, 0.6;
  Eigen::MatrixXd mesh = rig.evaluate(beyond);
  test::Rng rng(3);
  for (int v = 0; v < rig.numVertices(); ++v)
    for (int k = 0; k < 3; ++k) mesh(v, k) += 0.05 * rng.normal();
  const RigCurveFit fit(rig, vertices);
  Eigen::VectorXd w;
  const RigCurveFitResult r = fit.fit(mesh, w);
  EXPECT_NEAR(r.sumSquares, stackedSumSquares(rig, vertices, mesh, w), 1e-9 * (1 + r.sumSquares));

  // Projected gradient on |A w - b|^2 with A the stacked 3V by 3 matrix, step 1 / L.
  Eigen::MatrixXd A(3 * rig.numVertices(), 3);
  Eigen::VectorXd b(3 * rig.numVertices());
  for (int v = 0; v < rig.numVertices(); ++v)
    for (int k = 0; k < 3; ++k) {
      for (int p = 0; p < 3; ++p) A(3 * v + k, p) = rig.deltas[p](v, k);
      b[3 * v + k] = mesh(v, k) - rig.neutral(v, k);
    }
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const double L = AtA.trace();  // >= the largest eigenvalue
  Eigen::VectorXd pg = Eigen::VectorXd::Constant(3, 0.5);
  for (int it = 0; it < 200000; ++it) {
    pg -= (AtA * pg - A.transpose() * b) / L;
    pg = pg.cwiseMax(0.0).cwiseMin(1.0);
  }
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(w[p], pg[p], 1e-6) << "pose " << p;
  EXPECT_DOUBLE_EQ(w[0], 1.0);  // the target lies beyond the box: the bounds bind
  EXPECT_DOUBLE_EQ(w[1], 0.0);

  // Brute force: no grid point does better than the fit.
  const int n = 40;
  double best = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        Eigen::Vector3d g(double(i) / n, double(j) / n, double(k) / n);
        best = std::min(best, (A * g - b).squaredNorm());
      }
  EXPECT_LE(r.sumSquares, best + 1e-9);
  EXPECT_GT(r.sumSquares, 0.0);
}

TEST(RigCurveFit, WarmStartGivesTheSameWeights) {
  test::GridRigOptions o;
  o.rows = o.cols = 12;
  o.poses = 5;
  const Rig rig = test::makeGridRig(o);
  const RigCurveFit fit(rig, rig.movingVertices());
  Eigen::VectorXd t(5);
  t << 1.3, 0.2, -0.5, 0.9, 0.4;
  const Eigen::MatrixXd mesh = rig.evaluate(t);
  Eigen::VectorXd cold, warm = Eigen::VectorXd::Constant(5, 1.0);
  fit.fit(mesh, cold);
  fit.fit(mesh, warm);
  for (int p = 0; p < 5; ++p) EXPECT_NEAR(cold[p], warm[p], 1e-9);
}

TEST(RigCurveFit, EvaluateWritesSolvedWeightsForGlobalAndFittedCurvesForLocal) {
  test::GridRigOptions o;
  o.rows = o.cols = 14;
  o.poses = 5;
  auto rig = test::shared(test::makeGridRig(o));
  const std::vector<int> markers = test::gridLattice(o, 3);
  auto take = test::shared(test::makeGridTake(*rig, markers, 12, 11, 0.8));
  Retargeter r(rig, take, markers);
  const RigCurveFit fit(*rig, rig->movingVertices());
  for (SolverKind kind : {SolverKind::Global, SolverKind::Bp}) {
    SolveParams params;
    params.solver = kind;
    if (kind != SolverKind::Global) r.precompute();
    const TakeSolution s = r.solve(params);
    const Evaluation ev = evaluate(r, s, nullptr);
    ASSERT_EQ(ev.curves.rows(), 12);
    double sum = 0.0;
    for (int f = 0; f < 12; ++f) {
      const Eigen::MatrixXd mesh = r.blendFrame(s.frames[f]);
      const Eigen::VectorXd c = ev.curves.row(f).transpose();
      if (kind == SolverKind::Global) {
        const Eigen::VectorXd& solved = std::get<GlobalFrame>(s.frames[f]).weights;
        EXPECT_EQ(c, solved) << "frame " << f;
      } else {
        // Each frame's curve is the fit's minimiser: no nearby point of the box does better.
        const double here = stackedSumSquares(*rig, fit.vertices(), mesh, c);
        for (int p = 0; p < 5; ++p)
          for (double step : {-1e-3, 1e-3}) {
            Eigen::VectorXd d = c;
            d[p] = std::max(0.0, std::min(1.0, d[p] + step));
            EXPECT_GE(stackedSumSquares(*rig, fit.vertices(), mesh, d), here - 1e-12) << "frame " << f;
          }
      }
      sum += stackedSumSquares(*rig, fit.vertices(), mesh, c);
    }
    const double rms = std::sqrt(sum / (12.0 * fit.vertices().size()));
    EXPECT_NEAR(ev.curveFitRms, rms, 1e-9 * (1 + rms)) << solverName(kind);
    if (kind == SolverKind::Global) {
      EXPECT_LT(ev.curveFitRms, 1e-9);
    }
  }
}

}  // namespace
}  // namespace blendmap::core
