#include "core/model/cost_scale.h"

#include <algorithm>
#include <cmath>

namespace blendmap::core {

double takeMotionSigma2(const std::vector<Eigen::MatrixXd>& displacement, const std::vector<int>& featureMarkers,
                        const FeatureGraph& graph, const TakeMotionOptions& options) {
  const int nf = static_cast<int>(displacement.size()), F = static_cast<int>(featureMarkers.size());
  if (nf == 0 || F == 0) return 0.0;
  const long perFrame = F;
  const int stride =
      static_cast<int>(std::max<long>(1, (static_cast<long>(nf) * perFrame) / std::max(1L, options.maxSamples)));
  std::vector<std::vector<int>> patches(F);
  for (int i = 0; i < F; ++i) patches[i] = graph.patch(i);
  std::vector<double> samples;
  std::vector<double> norm2(F);
  std::vector<char> have(F);
  for (int f = 0; f < nf; f += stride) {
    const Eigen::MatrixXd& D = displacement[f];
    for (int j = 0; j < F; ++j) {
      const int m = featureMarkers[j];
      have[j] = m >= 0 && m < D.rows() && !std::isnan(D(m, 0));
      norm2[j] = have[j] ? D.row(m).squaredNorm() : 0.0;
    }
    for (int i = 0; i < F; ++i) {
      double sum = 0.0;
      int n = 0;
      for (int j : patches[i])
        if (have[j]) sum += norm2[j], ++n;
      if (n > 0) samples.push_back(sum / n);
    }
  }
  if (samples.empty()) return 0.0;
  const double q = std::clamp(options.quantile, 0.0, 1.0);
  const size_t k = std::min(samples.size() - 1, static_cast<size_t>(q * static_cast<double>(samples.size() - 1) + 0.5));
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(k), samples.end());
  const double s = samples[k];
  return std::isfinite(s) && s > 0.0 ? s : 0.0;
}

EffectiveScale effectiveScale(CostScale requested, double takeSigma2, double rigSigma2, double takeFloor) {
  if (requested == CostScale::Raw) return {1.0, CostScale::Raw};
  if (requested == CostScale::Take && takeSigma2 > 0.0 && std::isfinite(takeSigma2))
    return {std::max(takeSigma2, takeFloor * rigSigma2), CostScale::Take};
  return {rigSigma2, CostScale::Rig};
}

double rigPoseSigma2(const std::vector<Eigen::MatrixXd>& deltas, const std::vector<int>& vertices) {
  double sum = 0.0;
  for (int v : vertices)
    for (const Eigen::MatrixXd& d : deltas) sum += d.row(v).squaredNorm();
  const double n = static_cast<double>(vertices.size()) * static_cast<double>(deltas.size());
  return n > 0 ? sum / n : 0.0;
}

}  // namespace blendmap::core
