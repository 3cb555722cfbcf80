#pragma once
// Global bounded least squares: the solve most users run today, and the comparison every local variant must face.
//
// Per frame, one weight per pose for the whole face, from all observed feature markers at once:
//
//   minimise  (1 / (M sigma^2)) sum_m |sum_p w_p delta_p(v_m) - r_m|^2  +  lambda_t |w - w_prev|^2
//             +  l1 sum_p w_p  +  l2 |w|^2
//   subject to 0 <= w_p <= 1
//
// with M the present feature markers of the frame, delta_p(v) = P_p(v) - P0(v), r_m the aligned target displacement
// and sigma^2 the cost normalisation of method.md (the same one the local costs use, so lambda_t is unit-free like
// k_t). The temporal term is optional (lambda_t = 0 by default) and causal: w_prev is the previous frame's solution.
// l1 (sparsity: with w >= 0 the L1 norm is sum_p w_p) and l2 (a pull towards the neutral) are the regularisation a
// published inverse-rig solver would add; the Retargeter chooses them by held-out-marker cross-validation on the take
// (GlobalRegularisation::Auto, retarget/global_regularisation.h), or takes them as given (Manual), or sets both to 0
// (Off: plain bounded least squares, what this solver was before the regularisation).
// A small dense box-constrained QP (n - 1 unknowns; ICT-FaceKit: 57) solved exactly by bounded_qp.h, warm-started
// from the previous frame. The fit itself is align/pose_weight_fit.h, which expression-compensated alignment uses
// too; this class adds the method's normalisation and the solver's options. The blended mesh is Rig::evaluate(w).
// Pose sets, labels and flips do not apply.

#include <Eigen/Core>
#include <vector>

#include "core/align/pose_weight_fit.h"
#include "core/formats/rig.h"
#include "core/math/bounded_qp.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

/// How the global solve's l1 and l2 are set.
enum class GlobalRegularisation {
  Off,     ///< l1 = l2 = 0: plain bounded least squares
  Auto,    ///< chosen per take by held-out-marker cross-validation (the Retargeter fills in l1 and l2)
  Manual,  ///< l1 and l2 as given
};
inline constexpr EnumNames<GlobalRegularisation, 3> kGlobalRegularisationNames{
    "global regularisation",
    {{{GlobalRegularisation::Auto, "auto"},
      {GlobalRegularisation::Off, "off"},
      {GlobalRegularisation::Manual, "manual"}}}};

struct GlobalSolveOptions {
  /// lambda_t: weight of |w - w_prev|^2 against the normalised data term (0 = every frame on its own).
  double temporal = 0.0;
  /// Where l1 and l2 come from. GlobalSolver::solveFrame uses l1 and l2 as they are unless this is Off (then 0);
  /// Retargeter::solve and solveFrame replace them with the cross-validated choice under Auto.
  GlobalRegularisation regularisation = GlobalRegularisation::Auto;
  /// l1: weight of the sparsity term sum_p w_p against the normalised data term (unit-free like lambda_t).
  double l1 = 0.0;
  /// l2: weight of |w|^2 (towards the neutral) against the normalised data term (unit-free like lambda_t).
  double l2 = 0.0;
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
  /// Returns the QP statistics; `dataCost`, `temporalCost` and `regularisationCost` (may be null) receive the terms
  /// at the solution.
  BoundedQpStats solveFrame(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                            const GlobalSolveOptions& options, Eigen::VectorXd& w, double* dataCost = nullptr,
                            double* temporalCost = nullptr, double* regularisationCost = nullptr) const;

  int numPoses() const { return fit_.numPoses(); }

 private:
  double sigma2_ = 1.0;
  PoseWeightFit fit_;  ///< on the feature vertices
};

/// Number of weights above `threshold`.
int countActivePoses(const Eigen::VectorXd& w, double threshold);

}  // namespace blendmap::core
