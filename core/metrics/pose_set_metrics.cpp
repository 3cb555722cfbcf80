#include "core/metrics/pose_set_metrics.h"

namespace blendmap::core {

void poseSetMetrics(const std::vector<std::vector<uint64_t>>& masks, const FeatureGraph& graph, TakeMetrics& out) {
  labelingMetrics(masks, graph, measureSetLabels, out);
}

}  // namespace blendmap::core
