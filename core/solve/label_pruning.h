#pragma once
// Label pruning that provably loses nothing (issue 16): per feature, only the pose pairs that can still win.
//
// Dead-end elimination (Goldstein's criterion) for the causal energy of method.md: a label l with
//   R_i(l) - R_i(m) > (k_s deg(i) + k_t) S(l, m)    for some other label m                 (the bound)
// is beaten by m whatever the neighbours and the previous frame chose, because S obeys the triangle inequality
// (|S(l, t) - S(m, t)| <= S(l, m)): swapping l for m raises no smoothness term by more than S(l, m) per edge and the
// temporal term by at most k_t S(l, m), and lowers the data term by more. Each label is tested against its best
// dominator, min_m R(m) + B S(l, m), found in O(L + P) like method.md's fast message. Min-sum BP messages have the
// same Lipschitz property (m(l) >= m(m) - k_s S(l, m)), so in BP a pruned label is never the minimiser inside a
// message its feature sends, nor its feature's argmin belief: BP on the pruned lists sends the unpruned solve's
// messages on the labels kept (messages normalised by min h, which a kept label attains) and picks the same labels.
// The bound holds for every previous frame, so one pruning of a frame's R serves every k_s' <= k_s, k_t' <= k_t.
//
// `maxCandidates` adds a heuristic cut on top (the cheapest labels by R, m always kept): exactness is then lost, and
// what it costs is measured as an energy difference against the exact lists (BENCHMARKS.md).

#include <cstddef>
#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

/// Per feature, the labels kept and their data costs, in compressed rows; each feature's labels ascending.
struct CandidateLabels {
  std::vector<int> offsets{0};  ///< F + 1
  std::vector<int> labels;      ///< label indices (LabelSet order)
  std::vector<float> unary;     ///< R_i of each kept label (normalised cost units)
  /// How many kept labels the heuristic cap removed in all (0: the lists are exact).
  long cut = 0;
  int numFeatures() const { return static_cast<int>(offsets.size()) - 1; }
  int size(int i) const { return offsets[i + 1] - offsets[i]; }
  double meanSize() const { return numFeatures() ? static_cast<double>(labels.size()) / numFeatures() : 0.0; }
  size_t bytes() const { return offsets.size() * sizeof(int) + labels.size() * (sizeof(int) + sizeof(float)); }
};

struct PruneOptions {
  /// Smoothness weights the lists must stay exact for (normalised cost units): any solve with k_s, k_t at or below
  /// them may use the lists.
  double ks = 0.1, kt = 0.1;
  /// Heuristic cap on labels per feature after the exact bound (0 = none: exact).
  int maxCandidates = 0;
};

/// Prunes one frame's unary costs (`unary` F by L row-major, F = graph.numFeatures()). A feature whose costs are not
/// all finite keeps every label (the solver then reports it). Float rounding is absorbed by a small slack, so a label
/// the exact bound keeps is never dropped.
CandidateLabels pruneLabels(const LabelSet& labels, const FeatureGraph& graph, const float* unary,
                            const PruneOptions& options);
/// The same into `out`, reusing its buffers (per-frame lists of a dense take are tens of MB).
void pruneLabels(const LabelSet& labels, const FeatureGraph& graph, const float* unary, const PruneOptions& options,
                 CandidateLabels& out);

}  // namespace blendmap::core
