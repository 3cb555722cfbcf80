#include "core/metrics/pose_set_metrics.h"

namespace blendmap::core {

void poseSetMetrics(const std::vector<std::vector<uint64_t>>& masks, const FeatureGraph& graph, TakeMetrics& out) {
  const int nf = static_cast<int>(masks.size());
  out.frameFlips.assign(nf, 0);
  out.framePoses.assign(nf, 0);
  if (nf == 0) return;
  long flips = 0, samples = 0;
  double disc = 0.0, poses = 0.0;
  for (int f = 0; f < nf; ++f) {
    const auto& t = masks[f];
    if (f > 0) {
      int n = 0;
      for (size_t i = 0; i < t.size(); ++i) n += t[i] != masks[f - 1][i];
      out.frameFlips[f] = n;
      flips += n;
      samples += static_cast<long>(t.size());
    }
    if (!graph.edges.empty()) {
      int differ = 0;
      for (const auto& [i, j] : graph.edges) differ += t[i] != t[j];
      disc += static_cast<double>(differ) / graph.edges.size();
    }
    uint64_t all = 0;
    for (uint64_t m : t) all |= m;
    out.framePoses[f] = __builtin_popcountll(all);
    poses += out.framePoses[f];
  }
  out.labelFlips = samples ? static_cast<double>(flips) / samples : 0.0;
  out.edgeDiscontinuity = graph.edges.empty() ? 0.0 : disc / nf;
  out.posesPerFrame = poses / nf;
}

}  // namespace blendmap::core
