#pragma once
// Global bounded least squares: the solve most users run today, and the comparison every local variant must face.
//
// Per frame, one weight per pose for the whole face, from all observed feature markers at once:
//
//   minimise  (1 / (M sigma^2)) sum_m |sum_p w_p delta_p(v_m) - r_m|^2  +  lambda_t |w - w_prev|^2
//   subject to 0 <= w_p <= 1
//
// with M the present feature markers of the frame, delta_p(v) = P_p(v) - P0(v), r_m the aligned target displacement
// and sigma^2 the cost normalisation of method.md (the same one the local costs use, so lambda_t is unit-free like
// k_t). The temporal term is optional (lambda_t = 0 by default) and causal: w_prev is the previous frame's solution.
// A small dense box-constrained QP (n - 1 unknowns; ICT-FaceKit: 57) solved exactly by bounded_qp.h, warm-started
// from the previous frame. The fit itself is align/pose_weight_fit.h, which expression-compensated alignment uses
// too; this class adds the method's normalisation and the solver's options. The blended mesh is Rig::evaluate(w).
// Pose sets, labels and flips do not apply.

#include <Eigen/Core>
#include <vector>

#include "core/align/pose_weight_fit.h"
#include "core/formats/rig.h"
#include "core/math/bounded_qp.h"

namespace blendmap::core {

struct GlobalSolveOptions {
  /// lambda_t: weight of |w - w_prev|^2 against the normalised data term (0 = every frame on its own).
  double temporal = 0.0;
  /// Bounds of every pose weight.
  double lower = 0.0, upper = 1.0;
  /// A pose counts as active in a frame when its weight exceeds this (the "active poses per frame" metric).
  double activeThreshold = 0.01;
};

class GlobalSolver {
 public:
  /// `featureVertices[i]` is the rig vertex of feature i (the markers the solve sees); `sigma2` the normalisation
  /// (PatchCostModel::sigma2(); squared rig units). The rig must outlive the solver.
  GlobalSolver(const Rig& rig, const std::vector<int>& featureVertices, double sigma2);

  /// Solves one frame. `displacement` is F by 3 target displacements (NaN rows missing); `previous` the previous
  /// frame's weights or null. `w` (P) is the warm start on entry when it has P entries, the solution on exit.
  /// Returns the QP statistics; `dataCost` and `temporalCost` (may be null) receive the two terms at the solution.
  BoundedQpStats solveFrame(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                            const GlobalSolveOptions& options, Eigen::VectorXd& w, double* dataCost = nullptr,
                            double* temporalCost = nullptr) const;

  int numPoses() const { return fit_.numPoses(); }

 private:
  double sigma2_ = 1.0;
  PoseWeightFit fit_;  ///< on the feature vertices
};

/// Number of weights above `threshold`.
int countActivePoses(const Eigen::VectorXd& w, double threshold);

}  // namespace blendmap::core
