#include "core/solve/label_pruning.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace blendmap::core {

CandidateLabels pruneLabels(const LabelSet& labels, const FeatureGraph& graph, const float* unary,
                            const PruneOptions& options) {
  const int nf = graph.numFeatures(), L = labels.size();
  CandidateLabels out;
  out.offsets.reserve(nf + 1);
  std::vector<int> keep;
  for (int i = 0; i < nf; ++i) {
    const float* u = unary + static_cast<size_t>(i) * L;
    int m = 0;
    bool finite = true;
    for (int l = 0; l < L; ++l) {
      finite = finite && std::isfinite(u[l]);
      if (u[l] < u[m]) m = l;
    }
    keep.clear();
    if (!finite) {
      keep.resize(L);
      std::iota(keep.begin(), keep.end(), 0);
    } else {
      const double bound = options.ks * static_cast<double>(graph.neighbours[i].size()) + options.kt;
      const double base = u[m];
      const double slack = 1e-5 * (std::fabs(base) + bound) + 1e-7;  // float rounding of R and of the messages
      const int a = labels.poseA(m), b = labels.poseB(m);
      for (int l = 0; l < L; ++l) {
        const int shared = (labels.posesA()[l] == a) + (labels.posesA()[l] == b) + (labels.posesB()[l] == a) +
                           (labels.posesB()[l] == b);
        if (u[l] - base <= bound * (2 - shared) + slack) keep.push_back(l);
      }
      if (options.maxCandidates > 0 && static_cast<int>(keep.size()) > options.maxCandidates) {
        // The cheapest by R (ties to the lower label), m among them; then back to label order.
        const size_t cap = static_cast<size_t>(options.maxCandidates);
        std::nth_element(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(cap - 1), keep.end(),
                         [&](int x, int y) { return u[x] < u[y] || (u[x] == u[y] && x < y); });
        out.cut += static_cast<long>(keep.size() - cap);
        keep.resize(cap);
        std::sort(keep.begin(), keep.end());
      }
    }
    for (int l : keep) {
      out.labels.push_back(l);
      out.unary.push_back(u[l]);
    }
    out.offsets.push_back(static_cast<int>(out.labels.size()));
  }
  return out;
}

}  // namespace blendmap::core
