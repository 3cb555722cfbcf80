#pragma once
// The global weight fit: one weight per pose for the whole face, fitted to the displacements of a set of markers by
// bounded least squares. It is the global solver's per-frame solve (retarget/global_solver.h) and the expression
// step of expression-compensated alignment (alignment.h), so both fit exactly the same objective with the same code:
//
//   minimise  s sum_m |sum_p w_p delta_p(v_m) - r_m|^2  +  lambda |w - w_prev|^2  +  l1 sum_p w_p  +  l2 |w|^2
//   subject to  lo <= w_p <= hi
//
// with delta_p(v) = P_p(v) - P0(v) the rig's pose deltas at marker m's vertex, r_m its target displacement, and s
// either 1 (a plain sum of squares) or 1 / (M sigma^2) with M the markers present in the frame (method.md's cost
// normalisation, which makes lambda, l1 and l2 unit-free like k_t). l1 and l2 are the regularisation of a
// regularised inverse rig (L1: sparsity; L2: towards the neutral, w = 0); with lo >= 0 the L1 norm is the linear term
// sum_p w_p, so both fold into the same box QP (a ridge l2 I on the Hessian, a constant l1 on the gradient). The normal
// equations H = sum_m D_m^T D_m (D_m: 3 by P, the deltas at v_m) are summed once over every marker; a frame subtracts
// its missing markers. The P-unknown box QP is solved exactly by math/bounded_qp.h, warm-started from the caller's w.

#include <Eigen/Core>
#include <vector>

#include "core/formats/rig.h"
#include "core/math/bounded_qp.h"

namespace blendmap::core {

struct PoseWeightFitOptions {
  /// Bounds of every pose weight.
  double lower = 0.0, upper = 1.0;
  /// lambda: weight of |w - w_prev|^2 against the data term; applies only when a previous w is given.
  double temporal = 0.0;
  /// sigma^2 (squared rig units) of the normalised data term (1 / (M sigma^2)) |A w - r|^2; 0 = the plain sum of
  /// squares |A w - r|^2 (the minimiser is the same without a temporal term).
  double sigma2 = 0.0;
  /// l1: weight of the sparsity term sum_p |w_p| (= sum_p w_p, since it needs lower >= 0) against the data term.
  double l1 = 0.0;
  /// l2: weight of |w|^2 (a pull towards the neutral) against the data term.
  double l2 = 0.0;
};

/// What one fit did: the QP's statistics and the two terms of the objective at the solution.
struct PoseWeightFitResult {
  BoundedQpStats stats;
  int present = 0;                  ///< markers present in the frame
  double dataCost = 0.0;            ///< s |A w - r|^2 at the solution (0 without markers)
  double temporalCost = 0.0;        ///< lambda |w - w_prev|^2 at the solution (0 without the temporal term)
  double regularisationCost = 0.0;  ///< l1 sum_p w_p + l2 |w|^2 at the solution
};

class PoseWeightFit {
 public:
  /// `vertices[m]` is the rig vertex of marker m. Keeps the deltas at those vertices (not the rig).
  PoseWeightFit(const Rig& rig, const std::vector<int>& vertices);

  /// Fits one frame. `displacement` is #markers by 3 target displacements (NaN rows are missing markers);
  /// `previous` the previous frame's weights or null. `w` (P) is the warm start on entry when it has P entries (else
  /// it starts from `previous`, or zero), the solution on exit. With neither a marker present nor a temporal term the
  /// problem is empty and w is returned as it starts (the regularisation alone does not make it non-empty). Throws
  /// Error on bounds with lower > upper, a negative or non-finite temporal, l1 or l2 weight, l1 > 0 with lower < 0,
  /// or a displacement with the wrong number of rows.
  PoseWeightFitResult fit(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                          const PoseWeightFitOptions& options, Eigen::VectorXd& w) const;

  int numPoses() const { return numPoses_; }
  int numMarkers() const { return static_cast<int>(D_.size()); }
  /// 3 by P: the pose deltas at marker m's vertex (column p is delta_p(v_m)).
  const Eigen::MatrixXd& basis(int m) const { return D_[m]; }

 private:
  int numPoses_ = 0;
  std::vector<Eigen::MatrixXd> D_;  ///< per marker: 3 by P pose displacements at its vertex
  Eigen::MatrixXd Hfull_;           ///< sum over all markers of D^T D (P by P)
};

}  // namespace blendmap::core
