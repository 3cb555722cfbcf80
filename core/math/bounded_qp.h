#pragma once
// Small dense convex quadratic programs with box bounds: the engine of the global solver and of every weight refit.
//
//   minimise  q(w) = 1/2 w^T H w - g^T w     subject to  lo <= w <= hi   (componentwise)
//
// H is n by n, symmetric positive semi-definite (normal equations A^T A of a least-squares problem, possibly with a
// ridge); g, lo, hi, w have n entries. A least-squares problem min |A w - r|^2 maps to H = A^T A, g = A^T r.
//
// Method: a primal active-set method specialised to bounds (Nocedal & Wright, "Numerical Optimization", 2nd ed.,
// Algorithm 16.3). Each iteration solves the equality-constrained problem on the free variables (an LDLT of H_FF),
// steps towards its minimiser until a bound blocks (that variable joins the active set), and when the step is full
// releases the bound variable whose multiplier has the wrong sign. The start point `w` (warm start) decides the
// first active set: variables at a bound start fixed there. Exact in finitely many steps for strictly convex H; a
// tiny relative ridge handles semi-definite H (poses that move no observed marker stay where they start).

#include <Eigen/Core>

namespace blendmap::core {

struct BoundedQpOptions {
  /// Cap on active-set iterations (0 = 3 n + 20).
  int maxIterations = 0;
  /// Ridge added to H_FF's diagonal, relative to H's largest diagonal entry, so semi-definite problems solve.
  double relativeRidge = 1e-10;
  /// Multipliers within this (relative to max |g| + max diag H) count as the right sign.
  double relativeTolerance = 1e-10;
};

struct BoundedQpStats {
  int iterations = 0;      ///< active-set iterations run
  bool converged = false;  ///< the KKT conditions hold (within the tolerance) at the returned w
};

/// Solves the box-constrained QP. `w` is the warm start on entry (any size other than n starts from clamp(0)) and
/// the minimiser on exit; it is always feasible.
BoundedQpStats solveBoundedQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, Eigen::VectorXd& w, const BoundedQpOptions& options = {});

/// The same problem by projected Gauss-Seidel (coordinate descent with clamping), for larger problems (hundreds of
/// unknowns) where an approximate minimiser is enough: each sweep costs O(n^2) and decreases q; H must have a
/// positive diagonal. Stops after `maxSweeps` or when no weight moves by more than `tolerance`. Returns the sweeps.
int solveBoundedQpGaussSeidel(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, Eigen::VectorXd& w, int maxSweeps, double tolerance);

/// q(w) = 1/2 w^T H w - g^T w.
double boundedQpObjective(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& w);

/// Largest violation of the KKT conditions at w, in gradient units: for grad = H w - g, a free variable contributes
/// |grad_i|, one at its lower bound max(0, -grad_i), one at its upper bound max(0, grad_i); infeasibility counts as
/// infinite. 0 at the exact minimiser.
double boundedQpKktViolation(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                             const Eigen::VectorXd& hi, const Eigen::VectorXd& w);

}  // namespace blendmap::core
