#pragma once
// Blend-aware refit (a variant): re-solve the weights of the chosen pose sets jointly so that the *blended* mesh fits
// the markers.
//
// The paper fits each patch's weights on its own and blends them afterwards (method.md, "Blending"); at a marker the
// blended displacement is then a phi-weighted mix of several patches' fits, none of which was fitted to it alone.
// With the pose sets fixed, the blended displacement at feature marker m is linear in all set weights x_{i,q}:
//   u_m(x) = sum_i phi_i(v_m) sum_q x_{i,q} delta_{p(i,q)}(v_m)   (or the PerPose blend's coefficients),
// so we solve, per frame, the box-bounded least squares
//   minimise  (1 / (M sigma^2)) sum_m |u_m(x) - r_m|^2  +  (mu / F) sum_{i,q} (x_{i,q} - x0_{i,q})^2
//             + (lambda_s / F) sum_{ij in E} sum_{p in t_i ∩ t_j} (x_{i,p} - x_{j,p})^2,        0 <= x <= 1
// over the F * k weights, with x0 the per-patch weights (the regulariser keeps weights that no marker sees where the
// patch fit put them) and the optional last term asking neighbours that share a pose to agree on its weight (the
// truth of a blendshape performance has one weight per pose; spatial variation of a pose's weight between markers
// is error the markers cannot see). An optional causal temporal term (lambda_w / F) sum (x_{i,p} - x'_{i,p})^2 over
// the poses a feature kept from the previous frame (x' its refitted weights there) smooths weights over time as
// --global-kt does for the global solve. Projected Gauss-Seidel from x0 (math/bounded_qp.h). Only feature markers take
// part: held-out markers stay unseen. Pose sets (labels) do not change, so flips and poses per frame do not either.

#include <Eigen/Core>
#include <vector>

#include "core/blend/pose_set_blender.h"
#include "core/model/feature_graph.h"

namespace blendmap::core {

struct BlendRefitOptions {
  /// Refit the blended weights (off: the paper's per-patch weights are blended as they are).
  bool enabled = false;
  /// mu: pull towards the per-patch weights, against the normalised marker term.
  double regularisation = 0.01;
  /// lambda_s: agreement of neighbours' weights of shared poses (0 = off).
  double smoothness = 0.0;
  /// lambda_w: pull towards the previous frame's weights of the poses a feature kept (0 = off).
  double temporal = 0.0;
  /// Gauss-Seidel sweeps at most, and the weight change at which it stops.
  int maxSweeps = 200;
  double tolerance = 1e-5;
};

class BlendRefit {
 public:
  /// `featureVertices[i]` is feature i's vertex; the blend being fitted is `blender`'s (built on the same features).
  /// The rig and blender must outlive the refit.
  BlendRefit(const Rig& rig, const PoseSetBlender& blender, const FeatureGraph& graph,
             const std::vector<int>& featureVertices, double sigma2);

  /// Refits `sets` in place for one frame; `displacement` is F by 3 (NaN rows missing). Returns the sweeps run.
  /// `previous` (may be null) is the previous frame's refitted sets, for the temporal term.
  int refit(const Eigen::MatrixXd& displacement, PoseSetWeights& sets, const BlendRefitOptions& options,
            const PoseSetWeights* previous = nullptr) const;

 private:
  const Rig& rig_;
  const PoseSetBlender& blender_;
  const FeatureGraph& graph_;
  double sigma2_ = 1.0;
  std::vector<int> vertices_;
};

}  // namespace blendmap::core
