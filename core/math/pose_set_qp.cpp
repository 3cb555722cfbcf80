#include "core/math/pose_set_qp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace blendmap::core {

namespace {
using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSetSize + 1, kMaxSetSize + 1>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSetSize + 1, 1>;

double objective(int k, const double* G, const double* b, double c, const double* w) {
  double f = c;
  for (int q = 0; q < k; ++q) {
    f -= 2.0 * b[q] * w[q];
    for (int r = 0; r < k; ++r) f += w[q] * G[q * k + r] * w[r];
  }
  return f;
}
}  // namespace

SetFit fitPoseSet(int k, const double* G, const double* b, double c, WeightDomain domain) {
  if (k < 1 || k > kMaxSetSize) throw Error("internal: pose sets hold 1 to 6 poses");
  SetFit best;
  best.cost = std::numeric_limits<double>::infinity();
  double w[kMaxSetSize];
  int freeIdx[kMaxSetSize];
  // Face code: per variable 0 = at 0, 1 = at 1 (Box only), 2 = free; for Simplex one extra bit: sum = 1 active.
  const int states = domain == WeightDomain::Box ? 3 : 2;
  int total = 1;
  for (int q = 0; q < k; ++q) total *= states;
  const int planes = domain == WeightDomain::Simplex ? 2 : 1;
  for (int plane = 0; plane < planes; ++plane) {
    for (int code = 0; code < total; ++code) {
      int nfree = 0, x = code;
      for (int q = 0; q < k; ++q, x /= states) {
        const int s = x % states;
        const bool isFree = domain == WeightDomain::Box ? s == 2 : s == 1;
        w[q] = (domain == WeightDomain::Box && s == 1) ? 1.0 : 0.0;
        if (isFree) freeIdx[nfree++] = q;
      }
      if (plane == 1 && nfree == 0) continue;
      if (nfree > 0) {
        // Stationary point of f over the free variables (others fixed), with the plane sum = 1 as a Lagrange row.
        const int n = nfree + plane;
        SmallMat A(n, n);
        SmallVec rhs(n);
        A.setZero();
        for (int a = 0; a < nfree; ++a) {
          const int qa = freeIdx[a];
          double r = b[qa];
          for (int q = 0; q < k; ++q) r -= G[qa * k + q] * w[q];  // fixed variables (free ones are 0 here)
          rhs[a] = r;
          for (int bb = 0; bb < nfree; ++bb) A(a, bb) = G[qa * k + freeIdx[bb]];
          if (plane) A(a, nfree) = 0.5, A(nfree, a) = 1.0;  // (G w - b) + (lambda / 2) 1 = 0; sum = 1
        }
        if (plane) rhs[nfree] = 1.0;
        Eigen::FullPivLU<SmallMat> lu(A);
        lu.setThreshold(1e-10);
        if (!lu.isInvertible()) continue;
        const SmallVec z = lu.solve(rhs);
        if (!z.allFinite()) continue;
        bool feasible = true;
        double sum = 0.0;
        for (int a = 0; a < nfree; ++a) {
          const double v = z[a];
          if (v < -1e-12 || (domain == WeightDomain::Box && v > 1.0 + 1e-12)) feasible = false;
          w[freeIdx[a]] = std::clamp(v, 0.0, 1.0);
        }
        for (int q = 0; q < k; ++q) sum += w[q];
        if (domain == WeightDomain::Simplex && sum > 1.0 + 1e-12) feasible = false;
        if (!feasible) continue;
      }
      const double f = objective(k, G, b, c, w);
      if (f < best.cost) {
        best.cost = f;
        std::copy(w, w + k, best.w);
      }
    }
  }
  best.cost = std::max(0.0, best.cost);
  return best;
}

}  // namespace blendmap::core
