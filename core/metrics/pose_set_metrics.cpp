#include "core/metrics/pose_set_metrics.h"

namespace blendmap::core {

void poseSetMetrics(const std::vector<std::vector<uint64_t>>& masks, const FeatureGraph& graph, TakeMetrics& out) {
  labelingMetrics(
      masks, graph,
      [](const std::vector<uint64_t>& t) {
        uint64_t all = 0;
        for (uint64_t m : t) all |= m;
        return __builtin_popcountll(all);
      },
      out);
}

}  // namespace blendmap::core
