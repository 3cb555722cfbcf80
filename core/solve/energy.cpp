#include "core/solve/energy.h"

namespace blendmap::core {

EnergyTerms frameEnergy(const LabelSet& labels, const FeatureGraph& graph, const float* unary,
                        const std::vector<int>& t, const std::vector<int>& previous, double ks, double kt) {
  EnergyTerms e;
  const size_t L = static_cast<size_t>(labels.size());
  for (int i = 0; i < graph.numFeatures(); ++i) {
    e.unary += unary[i * L + t[i]];
    if (!previous.empty()) e.temporal += kt * labels.distance(t[i], previous[i]);
  }
  for (const auto& [i, j] : graph.edges) e.spatial += ks * labels.distance(t[i], t[j]);
  return e;
}

}  // namespace blendmap::core
