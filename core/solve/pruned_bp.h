#pragma once
// Min-sum loopy BP on pruned label lists (issue 16): BpSolver's schedule, normalisation and stopping rule over each
// feature's candidate pairs (label_pruning.h) instead of all L = P(P-1)/2 labels.
//
// The message i -> j is method.md's O(L + n) message restricted to the lists:
//   m_ij(t) = min( H[t], k_s + min(A[c], A[d]), 2 k_s + min h ) - min h,   t = {c, d} in j's list,
// with h over i's list, H[t] = h(t) when t is in i's list (+inf otherwise) and A[p] = min over i's labels containing
// p of h: O(K_i + K_j) per message, K the list sizes. Normalising by min h (not by the minimum over j's list) keeps
// every kept value equal to the unpruned solve's, so under exact pruning the labels are those of BpSolver given the
// same start and the same number of sweeps (tests/core/pruned_bp_test.cpp). Messages carry over between frames
// for the labels both frames' lists hold (a warm start as BpSolver's); a label new to a list starts at the largest
// value of its old message.

#include <cstdint>
#include <vector>

#include "core/model/directed_edges.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "core/solve/label_pruning.h"
#include "core/solve/visitor.h"

namespace blendmap::core {

class PrunedBpSolver {
 public:
  /// `labels` and `graph` must outlive the solver. Threads and SIMD of `options` do not apply (one thread, scalar).
  PrunedBpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options = {});

  /// Solves one frame over `candidates` (one list per feature); `previous` holds frame f-1's labels (LabelSet
  /// indices) or is empty. Writes the argmin-belief labels (LabelSet indices). Throws Cancelled if the visitor asks.
  BpFrameStats solveFrame(const CandidateLabels& candidates, const std::vector<int>& previous, double ks, double kt,
                          std::vector<int>& labelsOut, SolveVisitor* visitor = nullptr, int frameIndex = 0);

  void setOptions(const BpOptions& o) { options_ = o; }
  const BpOptions& options() const { return options_; }
  void resetMessages();
  /// Bytes held: lists, theta and messages of the last frame.
  size_t memoryBytes() const;

 private:
  void remapMessages(const CandidateLabels& next);
  void belief(int i, float* out) const;
  void sendMessages(int i, float ks, double& change);
  const LabelSet& labels_;
  const FeatureGraph& graph_;
  BpOptions options_;
  DirectedEdges edges_;
  CandidateLabels lists_;          ///< the current frame's lists (labels only; unary unused)
  std::vector<size_t> msgOffset_;  ///< per directed edge: start of its message (over the target's list), + end
  std::vector<float> messages_;
  std::vector<float> theta_;   ///< per candidate: R + k_t S(., previous)
  std::vector<float> lookup_;  ///< L entries, +inf but while a message is built
  std::vector<float> A_, belief_, h_;
  std::vector<float> spareMessages_;  ///< the previous frame's messages' buffer, reused by the next remap
  std::vector<size_t> spareOffset_;
  std::vector<uint8_t> dirty_;  ///< per directed edge: an input changed since the message was last sent
  long sent_ = 0;               ///< messages computed in the current frame
};

}  // namespace blendmap::core
