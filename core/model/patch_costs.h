#pragma once
// Unary costs R_i(t) of every feature for every pose set, from its local patch (method.md, "Labels and the
// retargeting error" and "Normalisation").
//
// For feature i with patch N_i, d_{i,p} stacks the pose displacements P_p(v_j) - P0(v_j) over j in N_i and rho_i
// stacks the target displacements r_j. The Gram matrix G_i = [<d_a, d_b>] is constant over frames, so a frame only
// needs b_i = [<rho_i, d_a>]_a and c_i = |rho_i|^2 (`project`), after which each label's QP is closed form
// (pose_pair_qp.h). Missing samples drop out of rho, b, c and G (a frame-specific Gram is built for that patch).
// R_i is divided by |present patch markers| * sigma^2 (cost_scale.h): by default sigma^2 is the take's own mean
// squared motion, so k_s and k_t mean the same on every take; method.md's rig sigma^2 (the mean over features and
// poses of |P_p(v_i) - P0(v_i)|^2) is CostScale::Rig. Either way k_s and k_t do not depend on the rig's units.

#include <Eigen/Core>
#include <vector>

#include "core/formats/rig.h"
#include "core/math/pose_pair_qp.h"
#include "core/model/cost_scale.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

struct CostOptions {
  /// What sigma^2 is (cost_scale.h): the take's motion (the default), the rig's poses (method.md) or none (Raw:
  /// costs in squared rig units).
  CostScale scale = CostScale::Take;
  /// With CostScale::Take, sigma^2 is at least this fraction of the rig's (cost_scale.h, effectiveScale). The takes
  /// we measured sit at 0.08 (the embedded default) to 0.31 (the ICT worked example) of the rig's.
  double takeFloor = 0.01;
  /// Which weights a pose set may take: the paper's convex combination (Simplex) or Box.
  WeightDomain domain = WeightDomain::Simplex;
};

/// What one frame contributes: per feature, b (P), c, the number of present patch markers and its Gram.
struct FrameProjection {
  Eigen::MatrixXf b;                          ///< P by F: column i is b_i
  std::vector<float> c;                       ///< F: |rho_i|^2
  std::vector<int> present;                   ///< F: present markers in the patch
  std::vector<int> gram;                      ///< F: -1 = the full-patch Gram, else index into `partialGrams`
  std::vector<Eigen::MatrixXf> partialGrams;  ///< P by P Grams of patches with missing samples (exactly symmetric)
};

class PatchCostModel {
 public:
  /// `featureVertices[i]` is feature i's rig vertex; the frame data passed later has one row per feature.
  /// `takeSigma2` is takeMotionSigma2() of the take (squared rig units), used with CostScale::Take; 0 (a take with no
  /// motion, or none given) falls back to the rig's sigma^2, and usedScale() then says Rig.
  PatchCostModel(const Rig& rig, const std::vector<int>& featureVertices, const FeatureGraph& graph,
                 const CostOptions& options = {}, double takeSigma2 = 0.0);

  int numFeatures() const { return static_cast<int>(patches_.size()); }
  int numPoses() const { return numPoses_; }
  const LabelSet& labels() const { return labels_; }
  const CostOptions& options() const { return options_; }
  const std::vector<int>& patch(int i) const { return patches_[i]; }
  /// sigma^2 of the normalisation in effect, squared rig units (1 with CostScale::Raw).
  double sigma2() const { return sigma2_; }
  /// method.md's rig sigma^2 at the features, whatever the scale in effect (squared rig units).
  double rigSigma2() const { return rigSigma2_; }
  /// The scale in effect: options().scale, or Rig when Take was asked for without a moving take.
  CostScale usedScale() const { return usedScale_; }
  /// 3 by P pose displacements at feature i's vertex.
  const Eigen::MatrixXf& featureDisplacements(int i) const { return D_[i]; }
  const Eigen::MatrixXf& gram(int i) const { return G_[i]; }

  /// Projects one frame's target displacements (F by 3, NaN rows missing) onto the pose displacements.
  FrameProjection project(const Eigen::MatrixXd& displacement) const;
  /// Unary costs of all features: out is F by L, row-major (out[i * L + l]). `threads` > 1 splits the features into
  /// that many blocks computed in parallel (the same numbers).
  void unary(const FrameProjection& frame, float* out, int threads = 1) const;
  /// Unary costs of one feature (L values), by the vectorised kernel (math/kernels.h); bitwise equal to
  /// unaryFeatureReference.
  void unaryFeature(const FrameProjection& frame, int i, float* out) const;
  /// The same costs by the scalar closed form, label by label (the test oracle of the kernel).
  void unaryFeatureReference(const FrameProjection& frame, int i, float* out) const;
  /// Cost and weights of one feature and label (the weights used for blending). The cost is normalised like unary.
  PairFit<float> fit(const FrameProjection& frame, int feature, int label) const;
  /// The factor that multiplies raw squared errors of feature i in this frame (0 when no marker is present).
  float scale(const FrameProjection& frame, int i) const;
  /// Bytes held by the model (Grams and displacements).
  size_t memoryBytes() const;

 private:
  const Eigen::MatrixXf& gramOf(const FrameProjection& frame, int i) const {
    return frame.gram[i] < 0 ? G_[i] : frame.partialGrams[frame.gram[i]];
  }
  /// scale(frame, i); when that is 0 (no marker of the patch present) the L costs in `out` are zeroed as well.
  float scaleOrClear(const FrameProjection& frame, int i, float* out) const;
  CostOptions options_;
  int numPoses_ = 0;
  LabelSet labels_;
  double sigma2_ = 1.0;
  double rigSigma2_ = 1.0;
  CostScale usedScale_ = CostScale::Rig;
  std::vector<std::vector<int>> patches_;
  std::vector<Eigen::MatrixXf> D_;  ///< per feature: 3 by P
  std::vector<Eigen::MatrixXf> G_;  ///< per feature: P by P full-patch Gram, exactly symmetric
  std::vector<float> diag_;         ///< F by P: the diagonals of G_, contiguous for the kernels
  static constexpr int kMaxStackPoses = 256;
};

}  // namespace blendmap::core
