#pragma once
// Min-sum loopy BP over per-feature lists of pose sets of k poses (k = 2..4): the label-space generalisation behind
// the pose-set variants (retarget/pose_set_solver.h). The paper's solver (bp_solver.h) is the special case of k = 2
// with every feature holding all C(P, 2) pairs.
//
// Feature i has its own candidate list of pose sets, each a bit mask of exactly k poses (P <= 64). The pairwise cost
// generalises the paper's Hamming distance: S(s, t) = k - |s ∩ t| (the neutral is shared by all), so the energy is
//   F(T) = sum_i [ R_i(t_i) + k_t S(t_i, t'_i) ] + k_s sum_{ij in E} S(t_i, t_j).
//
// The fast message generalises the O(L + n) trick: S depends only on the number j of shared poses, so
//   m(t) = min( min_s h(s) + k_s k,  min over non-empty u ⊆ t of  A[u] + k_s (k - |u|) ),  A[u] = min_{s ⊇ u} h(s)
// (u = s ∩ t reproduces every term exactly; smaller u only add dearer copies). A is a hash table over the 2^k - 1
// non-empty subsets of each sending label: O((K_i + K_j) 2^k) per message instead of O(K_i K_j). The textbook
// message is kept as the test oracle. Schedule, normalisation and stopping are those of BpSolver; messages start
// from zero each frame (the lists change from frame to frame).

#include <cstdint>
#include <vector>

#include "core/model/directed_edges.h"
#include "core/model/feature_graph.h"
#include "core/solve/bp_solver.h"

namespace blendmap::core {

/// One frame's label space: feature i's candidates are masks[offsets[i] .. offsets[i+1]).
struct SetLabelSpace {
  int k = 2;                    ///< poses per set
  std::vector<int> offsets{0};  ///< F + 1
  std::vector<uint64_t> masks;  ///< every candidate of every feature
  int numFeatures() const { return static_cast<int>(offsets.size()) - 1; }
  int size(int i) const { return offsets[i + 1] - offsets[i]; }
};

/// S(s, t) = k - |s ∩ t|.
inline int setDistance(int k, uint64_t s, uint64_t t) {
  return k - __builtin_popcountll(s & t);
}

/// Scratch space of the fast message (an open-addressing table of subset minima).
struct SubsetTable {
  std::vector<uint64_t> keys;
  std::vector<float> values;
};

/// m(t) for the `nTo` masks `to` from h over the `nFrom` masks `from`. Returns min(m) before normalisation.
float fastSetMessage(int k, const uint64_t* from, const float* h, int nFrom, const uint64_t* to, int nTo, float ks,
                     float* m, SubsetTable& scratch, bool normalise = true);
/// Textbook O(nFrom * nTo) message, same contract.
float naiveSetMessage(int k, const uint64_t* from, const float* h, int nFrom, const uint64_t* to, int nTo, float ks,
                      float* m, bool normalise = true);

class SetBpSolver {
 public:
  SetBpSolver(const FeatureGraph& graph, const BpOptions& options = {});

  /// Solves one frame. `unary` has one value per candidate (space.masks order); `previous` holds frame f-1's chosen
  /// mask per feature (empty: no temporal term). Writes each feature's chosen index within its own list.
  BpFrameStats solveFrame(const SetLabelSpace& space, const float* unary, const std::vector<uint64_t>& previous,
                          double ks, double kt, std::vector<int>& chosen, SolveVisitor* visitor = nullptr,
                          int frameIndex = 0);
  void setOptions(const BpOptions& o) { options_ = o; }

 private:
  void sendMessages(int i, float ks, double& change);
  void beliefs(int i, float* out) const;
  const FeatureGraph& graph_;
  BpOptions options_;
  const SetLabelSpace* space_ = nullptr;
  DirectedEdges edges_;            ///< the graph's directed edges, one message each
  std::vector<size_t> msgOffset_;  ///< start of each directed edge's message (length = the target's list size)
  std::vector<float> messages_, theta_, belief_, h_, m_;
  SubsetTable table_;
};

/// The energy F(T) of one frame's choice (indices within each feature's list).
double setFrameEnergy(const SetLabelSpace& space, const FeatureGraph& graph, const float* unary,
                      const std::vector<int>& chosen, const std::vector<uint64_t>& previous, double ks, double kt);

}  // namespace blendmap::core
