#include "core/solve/label_pruning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace blendmap::core {

CandidateLabels pruneLabels(const LabelSet& labels, const FeatureGraph& graph, const float* unary,
                            const PruneOptions& options) {
  CandidateLabels out;
  pruneLabels(labels, graph, unary, options, out);
  return out;
}

void pruneLabels(const LabelSet& labels, const FeatureGraph& graph, const float* unary, const PruneOptions& options,
                 CandidateLabels& out) {
  const int nf = graph.numFeatures(), L = labels.size();
  out.offsets.assign(1, 0);
  out.labels.clear();
  out.unary.clear();
  out.cut = 0;
  out.offsets.reserve(nf + 1);
  std::vector<int> keep, who1;
  std::vector<double> best1, best2;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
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
      // Goldstein's criterion with the best dominator of each label: l goes when some m has
      // R(l) - R(m) > B S(l, m), B = k_s deg + k_t, i.e. when R(l) > D(l) = min_{m != l} R(m) + B S(l, m), which the
      // O(L + n) trick gives from the two cheapest labels holding each pose and overall. Eliminating all such l at
      // once is safe: a dominator that is itself eliminated has a dominator that dominates l too (S obeys the
      // triangle inequality and R strictly decreases along the chain), so every pruned label keeps a kept dominator.
      const double bound = options.ks * static_cast<double>(graph.neighbours[i].size()) + options.kt;
      const double slack = 1e-5 * (std::fabs(u[m]) + bound) + 1e-7;  // float rounding of R and of the messages
      const int P = labels.numPoses();
      best1.assign(P, kInfinity), best2.assign(P, kInfinity);
      who1.assign(P, -1);
      double all1 = kInfinity, all2 = kInfinity;
      int allWho = -1;
      auto offer = [](double v, int l, double& b1, double& b2, int& w1) {
        if (v < b1) {
          b2 = b1, b1 = v, w1 = l;
        } else if (v < b2) {
          b2 = v;
        }
      };
      for (int l = 0; l < L; ++l) {
        const double v = u[l];
        offer(v, l, best1[labels.poseA(l)], best2[labels.poseA(l)], who1[labels.poseA(l)]);
        offer(v, l, best1[labels.poseB(l)], best2[labels.poseB(l)], who1[labels.poseB(l)]);
        offer(v, l, all1, all2, allWho);
      }
      for (int l = 0; l < L; ++l) {
        const int a = labels.poseA(l), b = labels.poseB(l);
        const double sharing = std::min(who1[a] == l ? best2[a] : best1[a], who1[b] == l ? best2[b] : best1[b]);
        const double dominator = std::min(sharing + bound, (allWho == l ? all2 : all1) + 2.0 * bound);
        if (u[l] <= dominator + slack) keep.push_back(l);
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
}

}  // namespace blendmap::core
