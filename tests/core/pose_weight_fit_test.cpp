// The global weight fit (core/align/pose_weight_fit.h) against the problem written out in full: the stacked
// 3M by P matrix A of pose deltas at the present markers, checked with the KKT conditions of |A w - r|^2 and with
// the data cost recomputed from A; and the global solver as the same fit with the method's normalisation.

#include "core/align/pose_weight_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/math/bounded_qp.h"
#include "core/retarget/global_solver.h"
#include "support/grid_rig.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

struct Problem {
  Rig rig;
  std::vector<int> vertices;
  Eigen::MatrixXd displacement;  // #markers by 3, some rows NaN
};

// Targets beyond what [0, 1] weights reach (so bounds are active), plus noise, with markers 2 and 5 missing.
Problem makeProblem() {
  test::GridRigOptions o;
  o.rows = o.cols = 12;
  o.poses = 7;
  Problem p;
  p.rig = test::makeGridRig(o);
  p.vertices = test::gridLattice(o, 3);
  Eigen::VectorXd truth(o.poses);
  truth << 0.3, 1.6, 0.0, -0.4, 0.8, 0.5, 1.2;
  const Eigen::MatrixXd mesh = p.rig.evaluate(truth);
  test::Rng rng(7);
  p.displacement.resize(static_cast<Eigen::Index>(p.vertices.size()), 3);
  for (size_t i = 0; i < p.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k)
      p.displacement(i, k) = mesh(p.vertices[i], k) - p.rig.neutral(p.vertices[i], k) + 0.05 * rng.normal();
  p.displacement.row(2).setConstant(std::nan(""));
  p.displacement.row(5).setConstant(std::nan(""));
  return p;
}

// A (3M by P) and r (3M) over the present markers, written out.
void stack(const Problem& p, Eigen::MatrixXd& A, Eigen::VectorXd& r) {
  std::vector<int> present;
  for (int i = 0; i < p.displacement.rows(); ++i)
    if (!std::isnan(p.displacement(i, 0))) present.push_back(i);
  const int P = p.rig.numPoses();
  A.resize(3 * static_cast<Eigen::Index>(present.size()), P);
  r.resize(A.rows());
  for (size_t k = 0; k < present.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      for (int q = 0; q < P; ++q) A(3 * k + c, q) = p.rig.deltas[q](p.vertices[present[k]], c);
      r[3 * k + c] = p.displacement(present[k], c);
    }
}

TEST(PoseWeightFit, SatisfiesTheKktConditionsOfTheWrittenOutProblemAndSkipsMissingMarkers) {
  const Problem p = makeProblem();
  const PoseWeightFit fit(p.rig, p.vertices);
  EXPECT_EQ(fit.numMarkers(), static_cast<int>(p.vertices.size()));
  Eigen::VectorXd w;
  const PoseWeightFitResult res = fit.fit(p.displacement, nullptr, PoseWeightFitOptions{}, w);
  ASSERT_TRUE(res.stats.converged);
  EXPECT_EQ(res.present, static_cast<int>(p.vertices.size()) - 2);
  Eigen::MatrixXd A;
  Eigen::VectorXd r;
  stack(p, A, r);
  const Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd g = A.transpose() * r;
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(w.size()), hi = Eigen::VectorXd::Ones(w.size());
  EXPECT_LE(boundedQpKktViolation(H, g, lo, hi, w), 1e-9 * (g.cwiseAbs().maxCoeff() + H.diagonal().maxCoeff()));
  EXPECT_NEAR(res.dataCost, (A * w - r).squaredNorm(), 1e-9 * r.squaredNorm());
  // The targets ask for weights outside [0, 1]: the bounds are active and hold.
  EXPECT_TRUE((w.array() >= 0.0).all() && (w.array() <= 1.0).all());
  EXPECT_TRUE((w.array() == 0.0).any() && (w.array() == 1.0).any());
}

TEST(PoseWeightFit, NormalisationScalesTheCostNotTheMinimiser) {
  const Problem p = makeProblem();
  const PoseWeightFit fit(p.rig, p.vertices);
  Eigen::VectorXd plain, normalised;
  const PoseWeightFitResult a = fit.fit(p.displacement, nullptr, PoseWeightFitOptions{}, plain);
  PoseWeightFitOptions o;
  o.sigma2 = 0.25;
  const PoseWeightFitResult b = fit.fit(p.displacement, nullptr, o, normalised);
  EXPECT_LE((plain - normalised).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(b.dataCost, a.dataCost / (a.present * o.sigma2), 1e-12 * a.dataCost);
}

TEST(PoseWeightFit, IsTheGlobalSolversFit) {
  const Problem p = makeProblem();
  const PoseWeightFit fit(p.rig, p.vertices);
  const GlobalSolver solver(p.rig, p.vertices, 0.25);
  GlobalSolveOptions go;
  go.temporal = 0.3;
  go.upper = 0.9;
  PoseWeightFitOptions fo;
  fo.temporal = go.temporal;
  fo.upper = go.upper;
  fo.sigma2 = 0.25;
  const Eigen::VectorXd previous = Eigen::VectorXd::Constant(p.rig.numPoses(), 0.5);
  Eigen::VectorXd ws, wf;
  double data = -1, temporal = -1;
  solver.solveFrame(p.displacement, &previous, go, ws, &data, &temporal);
  const PoseWeightFitResult r = fit.fit(p.displacement, &previous, fo, wf);
  EXPECT_TRUE(ws.cwiseEqual(wf).all());
  EXPECT_EQ(data, r.dataCost);
  EXPECT_EQ(temporal, r.temporalCost);
  EXPECT_GT(r.temporalCost, 0.0);
}

TEST(PoseWeightFit, EmptyFramesKeepTheStartAndBadOptionsAreRefused) {
  const Problem p = makeProblem();
  const PoseWeightFit fit(p.rig, p.vertices);
  const Eigen::MatrixXd none = Eigen::MatrixXd::Constant(p.displacement.rows(), 3, std::nan(""));
  Eigen::VectorXd w = Eigen::VectorXd::Constant(p.rig.numPoses(), 0.25);
  const PoseWeightFitResult r = fit.fit(none, nullptr, PoseWeightFitOptions{}, w);
  EXPECT_EQ(r.present, 0);
  EXPECT_TRUE((w.array() == 0.25).all());
  PoseWeightFitOptions inverted;
  inverted.lower = 1.0;
  inverted.upper = 0.0;
  EXPECT_NE(test::errorOf([&] { fit.fit(p.displacement, nullptr, inverted, w); }).find("lower <= upper"),
            std::string::npos);
  EXPECT_THROW(fit.fit(p.displacement.topRows(3), nullptr, PoseWeightFitOptions{}, w), Error);
}

}  // namespace
}  // namespace blendmap::core
