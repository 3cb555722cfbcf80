#pragma once
// The scale sigma^2 that makes the unary costs unit-free: R_i(t) is divided by |present patch markers| * sigma^2
// (method.md, "Normalisation"), so k_s and k_t are in units of sigma^2 per patch marker.
//
// method.md's sigma^2 is the rig's: the mean, over features and poses, of |P_p(v_i) - P0(v_i)|^2. It does not depend
// on the take, so how strong a given k is depends on how the take's motions compare with the rig's poses: measured on
// the embedded default, the ICT worked example and AnimFace Jaw and Eyebrows (issue 11), the k that keeps BP's error
// within 5% of the baseline's while cutting its flips and poses differs by 30x between them. The take-relative sigma^2
// (the default) is the typical unary scale the smoothness terms act on: the median, over features and frames, of the
// mean squared target displacement of the feature's patch (|rho_i|^2 / |present|, the cost of explaining nothing).
// With it one k (0.1) holds on all four takes. Why the median and not the mean: a take's large motions (a full
// jawOpen) dominate a mean but are a small share of the feature-frames whose labels k decides.

#include <Eigen/Core>
#include <vector>

#include "core/model/feature_graph.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class CostScale {
  Take,  ///< sigma^2 from the take's own motion (takeMotionSigma2): the same k means the same on every take
  Rig,   ///< method.md: sigma^2 from the rig's pose magnitudes at the features
  Raw,   ///< no normalisation: costs in squared rig units
};

/// The names of CostScale (--cost-scale, presets, sessions, report.json).
inline constexpr EnumNames<CostScale, 3> kCostScaleNames{"cost scale",
                                                         {{
                                                             {CostScale::Take, "take"},
                                                             {CostScale::Rig, "rig"},
                                                             {CostScale::Raw, "raw"},
                                                         }}};

struct TakeMotionOptions {
  /// Which quantile of the (feature, frame) patch motions is sigma^2 (0.5: the median).
  double quantile = 0.5;
  /// At most this many (feature, frame) samples are drawn (an even stride over frames): dense takes stay cheap.
  long maxSamples = 2'000'000;
};

/// The take-relative sigma^2 (squared rig units): the `quantile` over features i and frames f of
/// |rho_i(f)|^2 / |present markers of i's patch| (patches with no marker present are skipped). `displacement[f]` is
/// #M by 3 (NaN rows missing); feature i is take marker `featureMarkers[i]`, its patch graph.patch(i) (features). 0
/// when no feature moves (the caller then falls back to the rig's sigma^2).
double takeMotionSigma2(const std::vector<Eigen::MatrixXd>& displacement, const std::vector<int>& featureMarkers,
                        const FeatureGraph& graph, const TakeMotionOptions& options = {});

/// The sigma^2 a cost model uses (squared rig units) and which scale that is: Take gives max(takeSigma2,
/// takeFloor * rigSigma2), so a take that barely moves (its motion mostly noise) does not shrink every k towards
/// nothing, and falls back to Rig when the take does not move at all (takeSigma2 <= 0 or not finite); Rig gives
/// rigSigma2; Raw gives 1.
struct EffectiveScale {
  double sigma2 = 1.0;
  CostScale used = CostScale::Rig;
};
EffectiveScale effectiveScale(CostScale requested, double takeSigma2, double rigSigma2, double takeFloor);

/// method.md's rig sigma^2 (squared rig units) at the given vertices: the mean over them and over the poses of
/// |delta_p(v)|^2. `deltas[p]` is #V by 3.
double rigPoseSigma2(const std::vector<Eigen::MatrixXd>& deltas, const std::vector<int>& vertices);

}  // namespace blendmap::core
