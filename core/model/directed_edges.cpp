#include "core/model/directed_edges.h"

#include <algorithm>

namespace blendmap::core {

DirectedEdges::DirectedEdges(const FeatureGraph& graph) {
  const int nf = graph.numFeatures();
  offset.assign(nf + 1, 0);
  for (int i = 0; i < nf; ++i) offset[i + 1] = offset[i] + static_cast<int>(graph.neighbours[i].size());
  target.resize(offset[nf]);
  reverse.resize(offset[nf]);
  for (int i = 0; i < nf; ++i)
    for (int k = 0; k < static_cast<int>(graph.neighbours[i].size()); ++k)
      target[offset[i] + k] = graph.neighbours[i][k];
  for (int i = 0; i < nf; ++i)
    for (int e = offset[i]; e < offset[i + 1]; ++e) {
      const auto& nj = graph.neighbours[target[e]];
      reverse[e] = offset[target[e]] + static_cast<int>(std::lower_bound(nj.begin(), nj.end(), i) - nj.begin());
    }
}

}  // namespace blendmap::core
