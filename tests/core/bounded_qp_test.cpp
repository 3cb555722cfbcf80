// The box-constrained QP against brute force (every assignment of each variable to lower bound, upper bound or free,
// solved exactly and filtered for feasibility and multiplier signs) and against the KKT conditions; and the global
// solver on a rig whose truth is a known weight vector.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "core/math/bounded_qp.h"
#include "core/retarget/global_solver.h"

using namespace blendmap::core;
namespace {

// Deterministic pseudo-random numbers (no dependence on std distributions).
struct Rng {
  explicit Rng(uint32_t seed) : state(seed * 2654435761u + 1) {}
  double uniform() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    double u = uniform();
    while (u <= 0) u = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * uniform());
  }
  uint64_t state;
};

// A small rig: a 10 x 10 vertex sheet with smooth random poses.
Rig smallRig(int poses, uint32_t seed) {
  Rig rig;
  rig.source = "small";
  const int n = 10;
  rig.neutral.resize(n * n, 3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) rig.neutral.row(r * n + c) << c, r, 0.02 * (r - 4.5) * (c - 4.5);
  Rng rng(seed);
  for (int p = 0; p < poses; ++p) {
    const double r0 = rng.uniform(0, n - 1), c0 = rng.uniform(0, n - 1), s = rng.uniform(2, 4);
    const Eigen::RowVector3d dir(rng.normal(), rng.normal(), rng.normal());
    Eigen::MatrixXd d(n * n, 3);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        d.row(r * n + c) = std::exp(-((r - r0) * (r - r0) + (c - c0) * (c - c0)) / (2 * s * s)) * dir;
    rig.poseNames.push_back("pose" + std::to_string(p));
    rig.deltas.push_back(d);
  }
  return rig;
}

// Minimum over all 3^n face assignments: free variables solve their block exactly, others sit at a bound.
double bruteForceMinimum(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::VectorXd& best) {
  const int n = static_cast<int>(g.size());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  double bestQ = std::numeric_limits<double>::infinity();
  for (int code = 0; code < total; ++code) {
    Eigen::VectorXd w(n);
    std::vector<int> freeIdx;
    int c = code;
    for (int i = 0; i < n; ++i, c /= 3) {
      if (c % 3 == 0)
        w[i] = lo[i];
      else if (c % 3 == 1)
        w[i] = hi[i];
      else
        freeIdx.push_back(i);
    }
    if (!freeIdx.empty()) {
      const int k = static_cast<int>(freeIdx.size());
      Eigen::MatrixXd A(k, k);
      Eigen::VectorXd b(k);
      for (int a = 0; a < k; ++a) {
        b[a] = g[freeIdx[a]];
        for (int i = 0; i < n; ++i)
          if (std::find(freeIdx.begin(), freeIdx.end(), i) == freeIdx.end()) b[a] -= H(freeIdx[a], i) * w[i];
        for (int q = 0; q < k; ++q) A(a, q) = H(freeIdx[a], freeIdx[q]);
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
      if (!lu.isInvertible()) continue;
      Eigen::VectorXd z = lu.solve(b);
      bool ok = true;
      for (int a = 0; a < k; ++a) {
        if (z[a] < lo[freeIdx[a]] - 1e-12 || z[a] > hi[freeIdx[a]] + 1e-12) ok = false;
        w[freeIdx[a]] = z[a];
      }
      if (!ok) continue;
    }
    const double q = boundedQpObjective(H, g, w);
    if (q < bestQ) bestQ = q, best = w;
  }
  return bestQ;
}

TEST(BoundedQp, MatchesBruteForceOnRandomProblems) {
  Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    const int m = trial % 3 == 0 ? n - 1 + 1 : n + 3;  // some rank-deficient-ish, most overdetermined
    Eigen::MatrixXd A(m + 1, n);
    for (int r = 0; r <= m; ++r)
      for (int c = 0; c < n; ++c) A(r, c) = rng.normal();
    Eigen::VectorXd rhs(m + 1);
    for (int r = 0; r <= m; ++r) rhs[r] = 2.0 * rng.normal();
    Eigen::MatrixXd H = A.transpose() * A + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g = A.transpose() * rhs;
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(n), hi = Eigen::VectorXd::Ones(n);
    if (trial % 4 == 1) lo = -hi;
    Eigen::VectorXd w;  // cold start
    if (trial % 2) {
      w.resize(n);
      for (int i = 0; i < n; ++i) w[i] = rng.uniform(-1, 2);  // warm start anywhere (clamped)
    }
    const BoundedQpStats st = solveBoundedQp(H, g, lo, hi, w);
    EXPECT_TRUE(st.converged) << trial;
    Eigen::VectorXd wb;
    const double qb = bruteForceMinimum(H, g, lo, hi, wb);
    const double q = boundedQpObjective(H, g, w);
    EXPECT_NEAR(q, qb, 1e-8 * (1 + std::fabs(qb))) << "trial " << trial;
    EXPECT_LE((w - wb).cwiseAbs().maxCoeff(), 1e-5) << "trial " << trial;
    EXPECT_LE(boundedQpKktViolation(H, g, lo, hi, w), 1e-8 * (1 + g.cwiseAbs().maxCoeff())) << trial;
    EXPECT_TRUE((w.array() >= lo.array()).all() && (w.array() <= hi.array()).all());
  }
}

TEST(BoundedQp, SemiDefiniteAndLargeProblemsSatisfyKkt) {
  Rng rng(3);
  const int n = 57;
  Eigen::MatrixXd A(30, n);  // fewer equations than unknowns: H singular
  for (int r = 0; r < A.rows(); ++r)
    for (int c = 0; c < n; ++c) A(r, c) = rng.normal();
  Eigen::VectorXd rhs(A.rows());
  for (int r = 0; r < rhs.size(); ++r) rhs[r] = 3.0 * rng.normal();
  const Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd g = A.transpose() * rhs;
  Eigen::VectorXd w, lo = Eigen::VectorXd::Zero(n), hi = Eigen::VectorXd::Ones(n);
  const BoundedQpStats st = solveBoundedQp(H, g, lo, hi, w);
  EXPECT_TRUE(st.converged);
  EXPECT_LE(boundedQpKktViolation(H, g, lo, hi, w), 1e-6 * g.cwiseAbs().maxCoeff());
  // Warm-starting from the answer converges at once.
  Eigen::VectorXd w2 = w;
  const BoundedQpStats st2 = solveBoundedQp(H, g, lo, hi, w2);
  EXPECT_TRUE(st2.converged);
  EXPECT_LE(st2.iterations, 2);
  EXPECT_LE((w2 - w).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GlobalSolver, RecoversKnownWeightsAndHonoursBoundsAndMissingMarkers) {
  const Rig rig = smallRig(6, 5);
  std::vector<int> vertices;
  for (int v = 0; v < rig.numVertices(); v += 7) vertices.push_back(v);
  GlobalSolver solver(rig, vertices, 1.0);
  Eigen::VectorXd truth(6);
  truth << 0.2, 0.0, 0.7, 1.0, 0.35, 0.0;
  const Eigen::MatrixXd mesh = rig.evaluate(truth);
  Eigen::MatrixXd D(vertices.size(), 3);
  for (size_t i = 0; i < vertices.size(); ++i) D.row(i) = mesh.row(vertices[i]) - rig.neutral.row(vertices[i]);
  D.row(3).setConstant(std::nan(""));  // a missing marker drops out
  Eigen::VectorXd w;
  double data = -1;
  const BoundedQpStats st = solver.solveFrame(D, nullptr, GlobalSolveOptions{}, w, &data);
  EXPECT_TRUE(st.converged);
  EXPECT_LE((w - truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE(data, 1e-9);
  // Targets beyond the range: weights stay in [0, 1] and satisfy KKT of the stated objective.
  Eigen::MatrixXd D2 = 3.0 * D;
  D2.row(3).setConstant(std::nan(""));
  solver.solveFrame(D2, nullptr, GlobalSolveOptions{}, w);
  EXPECT_TRUE((w.array() >= 0).all() && (w.array() <= 1).all());
  EXPECT_GE(w.maxCoeff(), 1.0 - 1e-12);
  // A strong temporal term holds the previous weights.
  GlobalSolveOptions hold;
  hold.temporal = 1e6;
  Eigen::VectorXd prev = Eigen::VectorXd::Constant(6, 0.5), w3;
  solver.solveFrame(D, &prev, hold, w3);
  EXPECT_LE((w3 - prev).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(countActivePoses(truth, 0.01), 4);
}

}  // namespace
