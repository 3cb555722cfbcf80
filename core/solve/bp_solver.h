#pragma once
// Causal min-sum loopy belief propagation over the feature graph, one frame at a time (method.md, "Energy" and
// "Min-sum loopy BP"; Yedidia, Freeman & Weiss 2003).
//
// Frame f minimises sum_i [R_i(t_i) + k_t S(t_i, t'_i)] + k_s sum_E S(t_i, t_j), t' being frame f-1's labels, so
// the temporal term is a unary theta_i(s) = R_i(s) + k_t S(s, t'_i). Messages m_ij(t) = min_s [h(s) + k_s S(s, t)],
// h = theta_i + sum_{k in nb(i)\j} m_ki, use the O(L + P) form (bp_message.h) and are normalised to min 0. The
// schedule is a forward sweep over features in index order followed by a backward sweep, each feature sending all
// its messages from the latest beliefs. On a chain numbered in order one forward+backward pass is exact; other trees
// and numberings need more passes (each half-sweep moves information at least one edge, so at most the tree's
// diameter in half-sweeps), after which messages stop changing and the result is exact. Sweeps
// repeat until the largest message change falls below `tolerance` or `maxSweeps` is reached. Messages persist in
// the solver, so the next frame (or a re-solve of the same frame after k_s changes) starts warm.

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/model/directed_edges.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_layout.h"
#include "core/solve/label_pruning.h"
#include "core/solve/visitor.h"

namespace blendmap::core {

/// BpOptions::threads = 0 uses every core from this many features on (dense mode), one thread below.
constexpr int kAutoThreadFeatures = 2000;

struct BpOptions {
  /// Cap on forward+backward sweeps per frame.
  int maxSweeps = 6;
  /// Converged when the largest message change in a sweep is below this (normalised cost units).
  double tolerance = 1e-4;
  /// Damping lambda in [0, 1): m <- (1 - lambda) m_new + lambda m_old. Helps on graphs where BP oscillates.
  double damping = 0.0;
  /// Start each frame from the messages the previous solve left (off: from zero messages).
  bool warmStart = true;
  /// Use the O(L + P) message (off: the textbook O(L^2) message, for reference and benchmarks).
  bool fastMessages = true;
  /// Use the vectorised kernels (math/kernels.h) for beliefs, messages, the temporal term and the argmin; off: the
  /// scalar loops they reproduce bitwise (the test oracle). Damped messages always take the scalar path.
  bool simd = true;
  /// Threads for the sweeps (1: the calling thread only; 0: all cores on graphs of at least kAutoThreadFeatures
  /// features, else 1). The schedule does not depend on it: a forward sweep updates a feature after its
  /// lower-numbered neighbours (backward: higher), so threads take features in a dataflow order that respects exactly
  /// those dependencies (two features in flight are never neighbours) and every message sees the inputs it sees in
  /// the serial sweep; results are bitwise those of one thread. Pays on large graphs (dense mode); on ~100 features
  /// the synchronisation costs more than it saves.
  int threads = 1;
  /// Skip a message none of whose inputs (theta, k_s, the messages into its sender) changed since it was last sent:
  /// it would come out bitwise the same, with a change of 0, so labels, energies and sweep counts are unaffected.
  /// Kernel path only (simd, fast messages, no damping). Off: every message is recomputed every sweep.
  bool skipUnchanged = true;
  /// Label pruning (label_pruning.h): solve over per-feature lists of the pairs that can still win instead of all
  /// L labels (PrunedBpSolver). Exact (the same labels from the same start, fewer messages' worth of work) unless
  /// `pruneCap` is set. Threads, SIMD and message skipping then do not apply; the full message state (2|E| L floats,
  /// 335 MB on the dense ICT graph) is never allocated.
  bool prune = false;
  /// With `prune`: at most this many labels per feature after the exact bound, the cheapest by R (0 = exact only).
  int pruneCap = 0;
};

struct BpFrameStats {
  int sweeps = 0;          ///< sweeps run
  double change = 0.0;     ///< largest message change in the last sweep
  bool converged = false;  ///< change fell below the tolerance
  long messages = 0;       ///< messages computed (those skipped as unchanged not counted)
  /// With pruning: labels per feature kept on average, and labels the heuristic cap removed (0 when exact).
  double candidates = 0.0;
  long capped = 0;
  /// Threads the half-sweeps ran on: 1 for the serial loop, else the pool's size (BpOptions::threads resolved
  /// against the graph's size). 0 when no sweep ran (k_s = 0 or no edges).
  int sweepThreads = 0;
};

class BpSolver {
 public:
  BpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options = {});

  /// Solves one frame. `unary` is F by L row-major; `previous` holds frame f-1's labels or is empty. Writes the
  /// argmin-belief labels. Throws Cancelled if the visitor asks to stop.
  BpFrameStats solveFrame(const float* unary, const std::vector<int>& previous, double ks, double kt,
                          std::vector<int>& labelsOut, SolveVisitor* visitor = nullptr, int frameIndex = 0);

  /// Beliefs b_i(t) = theta_i(t) + sum_k m_ki(t) of feature i from the last solve (L values, LabelSet order).
  void beliefs(int feature, float* out) const;

  void resetMessages();
  /// The message state (2|E| messages in the internal layout of bp_layout.h): for warm starts, opaque otherwise.
  const std::vector<float>& messages() const { return messages_; }
  void setMessages(const std::vector<float>& m);
  const BpOptions& options() const { return options_; }
  void setOptions(const BpOptions& o) { options_ = o; }
  /// Number of directed messages (2 |E|).
  int numMessages() const { return edges_.size(); }
  const BpLayout& layout() const { return layout_; }
  /// Bytes held: messages, theta and the per-thread buffers (the pruned solver's when pruning).
  size_t memoryBytes() const;
  /// The threads a solve of this graph runs on under options().threads: the value if positive, else every core
  /// from kAutoThreadFeatures features on and 1 below.
  int effectiveThreads() const;

  BpSolver(const BpSolver&) = delete;
  BpSolver& operator=(const BpSolver&) = delete;
  ~BpSolver();

 private:
  /// Per-thread buffers of a sweep.
  struct Workspace {
    std::vector<float> belief;        ///< lanes
    std::vector<float> scratch;       ///< sendMessage's
    std::vector<float> h, m, old, A;  ///< the scalar reference path (labels in LabelSet order)
    long sent = 0;                    ///< messages computed in the current frame
  };
  struct Pool;
  void beliefLanes(int i, float* out) const;
  void markAllDirty();
  void sendMessages(int i, float ks, double& change, Workspace& w);
  /// One half-sweep (forward: index order) on `threads` threads (the pool when more than one); returns the largest
  /// change and sets `ranOn` to the threads it actually used (what BpFrameStats::sweepThreads reports).
  double halfSweep(bool forward, float ks, int threads, int& ranOn);
  /// Allocates the full message and theta state on the first unpruned solve.
  void ensureFullState();
  BpFrameStats solvePruned(const float* unary, const std::vector<int>& previous, double ks, double kt,
                           std::vector<int>& labelsOut, SolveVisitor* visitor, int frameIndex);
  const LabelSet& labels_;
  const FeatureGraph& graph_;
  BpOptions options_;
  std::unique_ptr<class PrunedBpSolver> pruned_;  ///< the pruned path's state, made on its first use
  CandidateLabels lists_;                         ///< the pruned path's lists of the last frame (buffers reused)
  BpLayout layout_;
  size_t stride_ = 0;            ///< floats per message / theta / belief: layout_.size()
  DirectedEdges edges_;          ///< the graph's directed edges, one message each
  std::vector<float> messages_;  ///< 2|E| by stride_
  std::vector<float> theta_;     ///< F by stride_, unary + temporal of the last frame (+inf on padding)
  Workspace work_;
  /// Dependencies of the forward (index order) and backward sweeps, for threads > 1: per feature the neighbours it
  /// waits for (a count) and the neighbours that wait for it (compressed rows).
  std::vector<int> forwardPredecessors_, forwardSuccessorStart_, forwardSuccessors_;
  std::vector<int> backwardPredecessors_, backwardSuccessorStart_, backwardSuccessors_;
  std::unique_ptr<Pool> pool_;  ///< worker threads, started on the first solve with threads > 1
  /// Per directed edge: some input of the message (theta, an incoming message, k_s) changed since it was last
  /// sent. Clean messages are skipped by the kernel path: recomputing them would give bitwise the same values (and a
  /// change of 0), so results and statistics are those of sending everything. Atomic because features of one level
  /// may mark the same neighbour's messages.
  std::unique_ptr<std::atomic<uint8_t>[]> dirty_;
};

/// The independent baseline (Pighin & Lewis 2006): each feature's argmin of R_i, ties to the lowest label.
void solveIndependent(const float* unary, int numFeatures, int numLabels, std::vector<int>& labelsOut);

}  // namespace blendmap::core
