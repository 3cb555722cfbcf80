#include "core/solve/bp_solver.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "core/math/kernels.h"
#include "core/solve/bp_message.h"
#include "core/solve/bp_sweeps.h"
#include "core/solve/pruned_bp.h"
#include "core/util/error.h"
#include "core/util/parallel_for.h"

namespace blendmap::core {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// The dependencies of a sweep: a feature waits for its neighbours that precede it in the sweep (forward: lower
// index). `predecessors[i]` counts them; successors of i (the neighbours that wait for it) are
// successor[successorStart[i] .. successorStart[i+1]).
void sweepDependencies(const FeatureGraph& graph, bool forward, std::vector<int>& predecessors,
                       std::vector<int>& successorStart, std::vector<int>& successor) {
  const int nf = graph.numFeatures();
  predecessors.assign(nf, 0);
  successorStart.assign(nf + 1, 0);
  successor.clear();
  for (int i = 0; i < nf; ++i) {
    for (int j : graph.neighbours[i]) {
      if (forward ? j < i : j > i)
        ++predecessors[i];
      else
        successor.push_back(j);
    }
    successorStart[i + 1] = static_cast<int>(successor.size());
  }
}
}  // namespace

// Worker threads that run a job over the features together with the calling thread. A feature is queued once every
// feature it depends on is done (a dataflow order with the sweep's dependencies, so no barriers: a thread that the
// OS deschedules holds up only what depends on its feature); threads take queued features in turn.
struct BpSolver::Pool {
  Pool(BpSolver& s, int n, int features) : solver(s), size(n), work(n), change(n), pending(features), queue(features) {
    for (Workspace& w : work) {
      w.belief.resize(s.work_.belief.size());
      w.scratch.resize(s.work_.scratch.size());
      w.h.resize(s.work_.h.size());
      w.m.resize(s.work_.m.size());
      w.old.resize(s.work_.old.size());
      w.A.resize(s.work_.A.size());
    }
    for (int t = 1; t < n; ++t) workers.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    quit.store(true);
    epoch.fetch_add(1, std::memory_order_release);
    epoch.notify_all();
    for (auto& w : workers) w.join();
  }
  void loop(int t) {
    uint64_t seen = 0;
    for (;;) {
      epoch.wait(seen, std::memory_order_acquire);
      seen = epoch.load(std::memory_order_acquire);
      if (quit.load()) return;
      runJob(t);
    }
  }
  void push(int i) { queue[tail.fetch_add(1, std::memory_order_relaxed)].store(i, std::memory_order_release); }
  void runJob(int t) {
    for (;;) {
      const int k = head.fetch_add(1, std::memory_order_relaxed);
      if (k >= count) break;
      int i, spins = 0;
      while ((i = queue[k].load(std::memory_order_acquire)) < 0)
        if (++spins > 64) std::this_thread::yield();
      fn(i, t);
      if (successor)
        for (int s = successorStart[i]; s < successorStart[i + 1]; ++s)
          if (pending[successor[s]].fetch_sub(1, std::memory_order_acq_rel) == 1) push(successor[s]);
    }
    finished.fetch_add(1, std::memory_order_acq_rel);
  }
  /// Runs fn(feature, thread) over features 0 .. n-1, each after its predecessors (nullptr: no dependencies).
  void run(int n, const std::vector<int>* predecessors, const std::vector<int>* starts, const std::vector<int>* succ,
           std::function<void(int, int)> f) {
    count = n;
    fn = std::move(f);
    successorStart = starts ? starts->data() : nullptr;
    successor = succ ? succ->data() : nullptr;
    for (int k = 0; k < n; ++k) queue[k].store(-1, std::memory_order_relaxed);
    head.store(0, std::memory_order_relaxed);
    tail.store(0, std::memory_order_relaxed);
    finished.store(0, std::memory_order_relaxed);
    for (int i = 0; i < n; ++i) {
      const int p = predecessors ? (*predecessors)[i] : 0;
      pending[i].store(p, std::memory_order_relaxed);
      if (p == 0) push(i);
    }
    epoch.fetch_add(1, std::memory_order_release);
    epoch.notify_all();
    runJob(0);
    for (int spins = 0; finished.load(std::memory_order_acquire) < size;)
      if (++spins > 64) std::this_thread::yield();
  }

  BpSolver& solver;
  const int size;
  std::vector<Workspace> work;
  std::vector<double> change;
  std::vector<std::atomic<int>> pending;  ///< per feature: predecessors not done yet
  std::vector<std::atomic<int>> queue;    ///< features in the order they became ready (-1: not yet)
  std::vector<std::thread> workers;
  std::atomic<int> head{0}, tail{0}, finished{0};
  std::atomic<uint64_t> epoch{0};
  std::atomic<bool> quit{false};
  int count = 0;
  const int* successorStart = nullptr;
  const int* successor = nullptr;
  std::function<void(int, int)> fn;
};

BpSolver::BpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options)
    : labels_(labels), graph_(graph), options_(options), layout_(labels), edges_(graph) {
  const int nf = graph.numFeatures();
  stride_ = static_cast<size_t>(layout_.size());
  (void)nf;
  const size_t L = static_cast<size_t>(labels.size());
  work_.belief.resize(stride_);
  work_.scratch.resize(static_cast<size_t>(layout_.shape().messageScratch()));
  work_.h.resize(L);
  work_.m.resize(L);
  work_.old.resize(L);
  work_.A.resize(static_cast<size_t>(labels.numPoses()));
  sweepDependencies(graph, true, forwardPredecessors_, forwardSuccessorStart_, forwardSuccessors_);
  sweepDependencies(graph, false, backwardPredecessors_, backwardSuccessorStart_, backwardSuccessors_);
  dirty_ = std::make_unique<std::atomic<uint8_t>[]>(edges_.target.size());
  markAllDirty();
}

void BpSolver::ensureFullState() {
  if (!messages_.empty() || edges_.target.empty()) {
    if (theta_.empty()) theta_.assign(static_cast<size_t>(graph_.numFeatures()) * stride_, kInf);
    return;
  }
  messages_.assign(edges_.target.size() * stride_, 0.0f);
  theta_.assign(static_cast<size_t>(graph_.numFeatures()) * stride_, kInf);
}

BpFrameStats BpSolver::solvePruned(const float* unary, const std::vector<int>& previous, double ks, double kt,
                                   std::vector<int>& labelsOut, SolveVisitor* visitor, int frameIndex) {
  if (!pruned_) pruned_ = std::make_unique<PrunedBpSolver>(labels_, graph_, options_);
  pruned_->setOptions(options_);
  PruneOptions po;
  po.ks = ks;
  po.kt = previous.empty() ? 0.0 : kt;
  po.maxCandidates = options_.pruneCap;
  pruneLabels(labels_, graph_, unary, po, lists_);
  BpFrameStats stats = pruned_->solveFrame(lists_, previous, ks, kt, labelsOut, visitor, frameIndex);
  stats.candidates = lists_.meanSize();
  stats.capped = lists_.cut;
  return stats;
}

void BpSolver::markAllDirty() {
  for (size_t e = 0; e < edges_.target.size(); ++e) dirty_[e].store(1, std::memory_order_relaxed);
}

BpSolver::~BpSolver() = default;

size_t BpSolver::memoryBytes() const {
  auto workBytes = [](const Workspace& w) {
    return (w.belief.size() + w.scratch.size() + w.h.size() + w.m.size() + w.old.size() + w.A.size()) * sizeof(float);
  };
  size_t b = (messages_.size() + theta_.size()) * sizeof(float) + workBytes(work_);
  if (pruned_) b += pruned_->memoryBytes();
  if (pool_)
    for (const Workspace& w : pool_->work) b += workBytes(w);
  return b;
}

int BpSolver::effectiveThreads() const {
  if (options_.threads <= 0 && graph_.numFeatures() < kAutoThreadFeatures) return 1;
  return resolveThreads(options_.threads, 256);
}

double BpSolver::halfSweep(bool forward, float ks, int threads, int& ranOn) {
  const int nf = graph_.numFeatures();
  // The thread count resolved by solveFrame, not options_.threads: 0 means "all cores on large graphs".
  if (threads <= 1 || nf < 2) {
    ranOn = 1;
    double change = 0.0;
    if (forward)
      for (int i = 0; i < nf; ++i) sendMessages(i, ks, change, work_);
    else
      for (int i = nf - 1; i >= 0; --i) sendMessages(i, ks, change, work_);
    return change;
  }
  ranOn = pool_->size;
  std::fill(pool_->change.begin(), pool_->change.end(), 0.0);
  pool_->run(nf, forward ? &forwardPredecessors_ : &backwardPredecessors_,
             forward ? &forwardSuccessorStart_ : &backwardSuccessorStart_,
             forward ? &forwardSuccessors_ : &backwardSuccessors_,
             [&](int i, int t) { sendMessages(i, ks, pool_->change[t], pool_->work[t]); });
  return *std::max_element(pool_->change.begin(), pool_->change.end());
}

void BpSolver::resetMessages() {
  std::fill(messages_.begin(), messages_.end(), 0.0f);
  if (pruned_) pruned_->resetMessages();
}

void BpSolver::setMessages(const std::vector<float>& m) {
  ensureFullState();
  if (m.size() != messages_.size()) throw Error("internal: message state of a different graph");
  messages_ = m;
}

void BpSolver::beliefLanes(int i, float* out) const {
  const float* theta = theta_.data() + static_cast<size_t>(i) * stride_;
  const int deg = edges_.offset[i + 1] - edges_.offset[i];
  if (options_.simd) {
    constexpr int kStack = 64;
    const float* stack[kStack];
    std::vector<const float*> heap;
    const float** in = deg <= kStack ? stack : (heap.resize(deg), heap.data());
    for (int k = 0; k < deg; ++k)
      in[k] = messages_.data() + static_cast<size_t>(edges_.reverse[edges_.offset[i] + k]) * stride_;
    simd::kernels().sumBeliefs(theta, in, deg, static_cast<int>(stride_), out);
    return;
  }
  std::copy(theta, theta + stride_, out);
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    const float* in = messages_.data() + static_cast<size_t>(edges_.reverse[e]) * stride_;
    for (size_t l = 0; l < stride_; ++l) out[l] += in[l];
  }
}

void BpSolver::beliefs(int i, float* out) const {
  if (theta_.empty()) throw Error("internal: beliefs of a BP solver that has only solved with pruned label lists");
  std::vector<float> lanes(stride_);
  beliefLanes(i, lanes.data());
  layout_.scatter(lanes.data(), out);
}

void BpSolver::sendMessages(int i, float ks, double& change, Workspace& w) {
  if (edges_.offset[i] == edges_.offset[i + 1]) return;
  const float lambda = static_cast<float>(options_.damping);
  float worst = 0.0f;
  if (options_.simd && options_.fastMessages && lambda == 0.0f) {
    // Only messages whose inputs changed since they were last sent: any other one would come out bitwise the same.
    const bool skip = options_.skipUnchanged;
    bool any = !skip;
    for (int e = edges_.offset[i]; e < edges_.offset[i + 1] && !any; ++e)
      any = dirty_[e].load(std::memory_order_relaxed);
    if (!any) return;
    beliefLanes(i, w.belief.data());
    // The fused kernel: h, A, the message, its normalisation and the change, in the circulant layout.
    const simd::Kernels& k = simd::kernels();
    const simd::CirculantShape shape = layout_.shape();
    for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
      if (skip && !dirty_[e].load(std::memory_order_relaxed)) continue;
      dirty_[e].store(0, std::memory_order_relaxed);
      ++w.sent;
      const float* in = messages_.data() + static_cast<size_t>(edges_.reverse[e]) * stride_;
      const float c = k.sendMessage(shape, w.belief.data(), in, ks, messages_.data() + static_cast<size_t>(e) * stride_,
                                    w.scratch.data());
      if (c > 0.0f) {
        // m_ij changed: every message j sends has a new input, the one back to i too (h = belief - m_ij is not
        // bitwise the sum without m_ij).
        const int j = edges_.target[e];
        for (int f = edges_.offset[j]; f < edges_.offset[j + 1]; ++f) dirty_[f].store(1, std::memory_order_relaxed);
      }
      worst = std::max(worst, c);
    }
    change = std::max(change, static_cast<double>(worst));
    return;
  }
  beliefLanes(i, w.belief.data());
  // The scalar reference: method.md's message on the labels in their own order, converted to and from the lanes.
  const size_t L = static_cast<size_t>(labels_.size());
  std::vector<float> belief(L);
  layout_.scatter(w.belief.data(), belief.data());
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    ++w.sent;
    const float* inLanes = messages_.data() + static_cast<size_t>(edges_.reverse[e]) * stride_;
    float* outLanes = messages_.data() + static_cast<size_t>(e) * stride_;
    float* h = w.h.data();
    float* m = w.m.data();
    float* out = w.old.data();
    layout_.scatter(inLanes, h);
    for (size_t l = 0; l < L; ++l) h[l] = belief[l] - h[l];
    if (options_.fastMessages)
      fastMessage(labels_, h, ks, m, w.A.data());
    else
      naiveMessage(labels_, h, ks, m);
    layout_.scatter(outLanes, out);
    float msgWorst = 0.0f;
    if (lambda > 0.0f) {
      float mmin = std::numeric_limits<float>::infinity();
      for (size_t l = 0; l < L; ++l) {
        m[l] = (1.0f - lambda) * m[l] + lambda * out[l];
        mmin = std::min(mmin, m[l]);
      }
      for (size_t l = 0; l < L; ++l) m[l] -= mmin;
    }
    for (size_t l = 0; l < L; ++l) msgWorst = std::max(msgWorst, std::fabs(m[l] - out[l]));
    layout_.gather(m, outLanes, 0.0f);
    change = std::max(change, static_cast<double>(msgWorst));
  }
}

BpFrameStats BpSolver::solveFrame(const float* unary, const std::vector<int>& previous, double ks, double kt,
                                  std::vector<int>& labelsOut, SolveVisitor* visitor, int frameIndex) {
  if (options_.prune) return solvePruned(unary, previous, ks, kt, labelsOut, visitor, frameIndex);
  ensureFullState();
  const int nf = graph_.numFeatures();
  const size_t L = static_cast<size_t>(labels_.size());
  const bool temporal = !previous.empty() && kt != 0.0;
  const float k = static_cast<float>(kt);
  const int threads = effectiveThreads();
  if (threads > 1 && (!pool_ || pool_->size != threads)) {
    pool_.reset();
    pool_ = std::make_unique<Pool>(*this, threads, nf);
  }
  // Runs fn(i, workspace) over all features, on the pool when there is one.
  auto forEachFeature = [&](const std::function<void(int, Workspace&)>& fn) {
    if (threads > 1)
      pool_->run(nf, nullptr, nullptr, nullptr, [&](int i, int t) { fn(i, pool_->work[t]); });
    else
      for (int i = 0; i < nf; ++i) fn(i, work_);
  };
  forEachFeature([&](int i, Workspace&) {
    const float* u = unary + i * L;
    float* th = theta_.data() + static_cast<size_t>(i) * stride_;
    layout_.gather(u, th, kInf);
    if (!temporal) return;
    const int prev = previous[i];
    if (options_.simd) {
      simd::kernels().addTemporal(layout_.lanePoseA(), layout_.lanePoseB(), static_cast<int>(stride_),
                                  labels_.poseA(prev), labels_.poseB(prev), k, th);
    } else {
      for (size_t l = 0; l < L; ++l)
        th[layout_.lane(static_cast<int>(l))] += k * static_cast<float>(labels_.distance(static_cast<int>(l), prev));
    }
  });
  if (!options_.warmStart) resetMessages();
  markAllDirty();  // theta (and perhaps k_s) changed: every message has new inputs
  work_.sent = 0;
  if (pool_)
    for (Workspace& w : pool_->work) w.sent = 0;
  BpFrameStats stats;
  const float fks = static_cast<float>(ks);
  if (ks != 0.0 && !graph_.edges.empty()) {
    runBpSweeps(options_, frameIndex, visitor, stats,
                [&](bool forward) { return halfSweep(forward, fks, threads, stats.sweepThreads); });
  } else {
    // Without spatial coupling the beliefs are the unaries; stale messages from another k_s must not leak in.
    resetMessages();
    stats.converged = true;
  }
  stats.messages = work_.sent;
  if (pool_)
    for (const Workspace& w : pool_->work) stats.messages += w.sent;
  labelsOut.resize(nf);
  forEachFeature([&](int i, Workspace& w) {
    beliefLanes(i, w.belief.data());
    if (options_.simd) {
      labelsOut[i] = simd::kernels().argminLabel(w.belief.data(), layout_.labelOfLane(), static_cast<int>(stride_));
    } else {
      layout_.scatter(w.belief.data(), w.h.data());
      const auto best = std::min_element(w.h.begin(), w.h.end());
      // min_element over NaN returns the first element; the SIMD argmin returns "none". Both mean no label.
      labelsOut[i] = std::isnan(*best) ? -1 : static_cast<int>(best - w.h.begin());
    }
  });
  for (int i = 0; i < nf; ++i)
    if (!labels_.valid(labelsOut[i])) {
      resetMessages();  // NaN messages must not warm-start the next frame
      requireValidLabel(labels_, labelsOut[i], i, frameIndex);
    }
  return stats;
}

void solveIndependent(const float* unary, int numFeatures, int numLabels, std::vector<int>& labelsOut) {
  labelsOut.resize(numFeatures);
  for (int i = 0; i < numFeatures; ++i) {
    const float* u = unary + static_cast<size_t>(i) * numLabels;
    const float* best = std::min_element(u, u + numLabels);
    labelsOut[i] = std::isnan(*best) ? -1 : static_cast<int>(best - u);
    if (labelsOut[i] < 0 || labelsOut[i] >= numLabels) {
      assert(!"solveIndependent: non-finite costs");
      throw Error("internal: no valid pose set for feature " + std::to_string(i) +
                  ": its costs are not finite. The take or rig probably holds an absurd value; please report this "
                  "with the input files");
    }
  }
}

}  // namespace blendmap::core
