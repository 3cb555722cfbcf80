#pragma once
// The label metrics of metrics.h (label flips, edge discontinuity, poses per frame) for pose sets of any size, each
// feature's set given as a bit mask of its poses (P <= 64). For pairs they equal labelMetrics exactly.

#include <cstdint>
#include <vector>

#include "core/metrics/metrics.h"
#include "core/model/feature_graph.h"

namespace blendmap::core {

/// `masks` is frames by features. Fills labelFlips, edgeDiscontinuity, posesPerFrame, frameFlips, framePoses.
void poseSetMetrics(const std::vector<std::vector<uint64_t>>& masks, const FeatureGraph& graph, TakeMetrics& out);

}  // namespace blendmap::core
