#include "core/math/bounded_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/util/error.h"

namespace blendmap::core {

double boundedQpObjective(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& w) {
  return 0.5 * w.dot(H * w) - g.dot(w);
}

double boundedQpKktViolation(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                             const Eigen::VectorXd& hi, const Eigen::VectorXd& w) {
  const Eigen::VectorXd grad = H * w - g;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w[i] < lo[i] || w[i] > hi[i]) return std::numeric_limits<double>::infinity();
    double v;
    if (w[i] <= lo[i] && w[i] >= hi[i])
      v = 0.0;  // lo == hi: fixed
    else if (w[i] <= lo[i])
      v = std::max(0.0, -grad[i]);
    else if (w[i] >= hi[i])
      v = std::max(0.0, grad[i]);
    else
      v = std::fabs(grad[i]);
    worst = std::max(worst, v);
  }
  return worst;
}

BoundedQpStats solveBoundedQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, Eigen::VectorXd& w, const BoundedQpOptions& options) {
  const Eigen::Index n = g.size();
  if (H.rows() != n || H.cols() != n || lo.size() != n || hi.size() != n)
    throw Error("internal: bounded QP with inconsistent sizes");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lo[i] <= hi[i])) throw Error("internal: bounded QP with lo > hi");
  if (w.size() != n) w = Eigen::VectorXd::Zero(n);
  w = w.cwiseMax(lo).cwiseMin(hi);
  BoundedQpStats stats;
  if (n == 0) {
    stats.converged = true;
    return stats;
  }
  // state: 0 free, -1 at lo, +1 at hi.
  std::vector<int> state(n, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (lo[i] == hi[i] || w[i] <= lo[i])
      state[i] = -1;
    else if (w[i] >= hi[i])
      state[i] = 1;
  }
  const double hmax = std::max(H.diagonal().cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const double ridge = options.relativeRidge * hmax;
  const double tol = options.relativeTolerance * (g.cwiseAbs().maxCoeff() + hmax);
  const int maxIter = options.maxIterations > 0 ? options.maxIterations : static_cast<int>(3 * n + 20);
  std::vector<Eigen::Index> freeIdx;
  Eigen::MatrixXd Hff;
  Eigen::VectorXd rhs, z;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  for (int iter = 0; iter < maxIter; ++iter) {
    stats.iterations = iter + 1;
    freeIdx.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (state[i] == 0) freeIdx.push_back(i);
    const Eigen::Index nf = static_cast<Eigen::Index>(freeIdx.size());
    bool fullStep = true;
    if (nf > 0) {
      // Minimiser over the free variables with the others fixed: H_FF z = g_F - H_F,fixed w_fixed.
      Hff.resize(nf, nf);
      rhs.resize(nf);
      const Eigen::VectorXd Hw = H * w;
      for (Eigen::Index a = 0; a < nf; ++a) {
        const Eigen::Index i = freeIdx[a];
        double fixedPart = Hw[i];
        for (Eigen::Index b = 0; b < nf; ++b) {
          Hff(a, b) = H(i, freeIdx[b]);
          fixedPart -= H(i, freeIdx[b]) * w[freeIdx[b]];
        }
        Hff(a, a) += ridge;
        rhs[a] = g[i] - fixedPart;
      }
      ldlt.compute(Hff);
      z = ldlt.solve(rhs);
      if (!z.allFinite()) break;
      // Largest step alpha in [0, 1] along z - w_F that keeps the free variables feasible.
      double alpha = 1.0;
      for (Eigen::Index a = 0; a < nf; ++a) {
        const Eigen::Index i = freeIdx[a];
        const double d = z[a] - w[i];
        if (d < 0 && w[i] + d < lo[i]) alpha = std::min(alpha, (lo[i] - w[i]) / d);
        if (d > 0 && w[i] + d > hi[i]) alpha = std::min(alpha, (hi[i] - w[i]) / d);
      }
      alpha = std::max(0.0, alpha);
      fullStep = alpha >= 1.0;
      for (Eigen::Index a = 0; a < nf; ++a) {
        const Eigen::Index i = freeIdx[a];
        const double target = fullStep ? z[a] : w[i] + alpha * (z[a] - w[i]);
        w[i] = std::clamp(target, lo[i], hi[i]);
      }
      if (!fullStep) {
        // Every variable the step ran into joins the active set.
        for (Eigen::Index a = 0; a < nf; ++a) {
          const Eigen::Index i = freeIdx[a];
          const double d = z[a] - w[i];
          const double span = std::max(1.0, hi[i] - lo[i]);
          if (d < 0 && w[i] - lo[i] <= 1e-14 * span)
            w[i] = lo[i], state[i] = -1;
          else if (d > 0 && hi[i] - w[i] <= 1e-14 * span)
            w[i] = hi[i], state[i] = 1;
        }
        continue;
      }
    }
    // Full step: release the bound variable with the most wrongly signed multiplier, or stop.
    const Eigen::VectorXd grad = H * w - g;
    Eigen::Index worst = -1;
    double worstV = tol;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (state[i] == 0 || lo[i] == hi[i]) continue;
      const double v = state[i] < 0 ? -grad[i] : grad[i];
      if (v > worstV) worstV = v, worst = i;
    }
    if (worst < 0) {
      stats.converged = true;
      break;
    }
    state[worst] = 0;
  }
  return stats;
}

int solveBoundedQpGaussSeidel(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, Eigen::VectorXd& w, int maxSweeps, double tolerance) {
  const Eigen::Index n = g.size();
  if (w.size() != n) w = Eigen::VectorXd::Zero(n);
  w = w.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd Hw = H * w;  // kept up to date as coordinates move
  int sweep = 0;
  for (; sweep < maxSweeps; ++sweep) {
    double moved = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double hii = H(i, i);
      if (!(hii > 0.0)) continue;
      const double target = std::clamp(w[i] - (Hw[i] - g[i]) / hii, lo[i], hi[i]);
      const double d = target - w[i];
      if (d == 0.0) continue;
      w[i] = target;
      Hw.noalias() += d * H.col(i);
      moved = std::max(moved, std::fabs(d));
    }
    if (moved <= tolerance) return sweep + 1;
  }
  return sweep;
}

}  // namespace blendmap::core
