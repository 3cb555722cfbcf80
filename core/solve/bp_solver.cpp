#include "core/solve/bp_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/simd/kernels.h"
#include "core/solve/bp_message.h"
#include "core/util/error.h"

namespace blendmap::core {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

BpSolver::BpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options)
    : labels_(labels), graph_(graph), options_(options), layout_(labels) {
  const int nf = graph.numFeatures();
  offset_.assign(nf + 1, 0);
  for (int i = 0; i < nf; ++i) offset_[i + 1] = offset_[i] + static_cast<int>(graph.neighbours[i].size());
  target_.resize(offset_[nf]);
  reverse_.resize(offset_[nf]);
  for (int i = 0; i < nf; ++i)
    for (int k = 0; k < static_cast<int>(graph.neighbours[i].size()); ++k)
      target_[offset_[i] + k] = graph.neighbours[i][k];
  for (int i = 0; i < nf; ++i)
    for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
      const int j = target_[e];
      const auto& nj = graph.neighbours[j];
      const int k = static_cast<int>(std::lower_bound(nj.begin(), nj.end(), i) - nj.begin());
      reverse_[e] = offset_[j] + k;
    }
  stride_ = static_cast<size_t>(layout_.size());
  messages_.assign(target_.size() * stride_, 0.0f);
  theta_.assign(static_cast<size_t>(nf) * stride_, kInf);
  const size_t L = static_cast<size_t>(labels.size());
  work_.belief.resize(stride_);
  work_.scratch.resize(static_cast<size_t>(layout_.shape().messageScratch()));
  work_.h.resize(L);
  work_.m.resize(L);
  work_.old.resize(L);
  work_.A.resize(static_cast<size_t>(labels.numPoses()));
}

void BpSolver::resetMessages() {
  std::fill(messages_.begin(), messages_.end(), 0.0f);
}

void BpSolver::setMessages(const std::vector<float>& m) {
  if (m.size() != messages_.size()) throw Error("internal: message state of a different graph");
  messages_ = m;
}

void BpSolver::beliefLanes(int i, float* out) const {
  const float* theta = theta_.data() + static_cast<size_t>(i) * stride_;
  const int deg = offset_[i + 1] - offset_[i];
  if (options_.simd) {
    constexpr int kStack = 64;
    const float* stack[kStack];
    std::vector<const float*> heap;
    const float** in = deg <= kStack ? stack : (heap.resize(deg), heap.data());
    for (int k = 0; k < deg; ++k) in[k] = messages_.data() + static_cast<size_t>(reverse_[offset_[i] + k]) * stride_;
    simd::kernels().sumBeliefs(theta, in, deg, static_cast<int>(stride_), out);
    return;
  }
  std::copy(theta, theta + stride_, out);
  for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
    const float* in = messages_.data() + static_cast<size_t>(reverse_[e]) * stride_;
    for (size_t l = 0; l < stride_; ++l) out[l] += in[l];
  }
}

void BpSolver::beliefs(int i, float* out) const {
  std::vector<float> lanes(stride_);
  beliefLanes(i, lanes.data());
  layout_.scatter(lanes.data(), out);
}

void BpSolver::sendMessages(int i, float ks, double& change, Workspace& w) {
  if (offset_[i] == offset_[i + 1]) return;
  beliefLanes(i, w.belief.data());
  const float lambda = static_cast<float>(options_.damping);
  float worst = 0.0f;
  if (options_.simd && options_.fastMessages && lambda == 0.0f) {
    // The fused kernel: h, A, the message, its normalisation and the change, in the circulant layout.
    const simd::Kernels& k = simd::kernels();
    const simd::CirculantShape shape = layout_.shape();
    for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
      const float* in = messages_.data() + static_cast<size_t>(reverse_[e]) * stride_;
      const float c = k.sendMessage(shape, w.belief.data(), in, ks, messages_.data() + static_cast<size_t>(e) * stride_,
                                    w.scratch.data());
      worst = std::max(worst, c);
    }
    change = std::max(change, static_cast<double>(worst));
    return;
  }
  // The scalar reference: method.md's message on the labels in their own order, converted to and from the lanes.
  const size_t L = static_cast<size_t>(labels_.size());
  std::vector<float> belief(L);
  layout_.scatter(w.belief.data(), belief.data());
  for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
    const float* inLanes = messages_.data() + static_cast<size_t>(reverse_[e]) * stride_;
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
  const int nf = graph_.numFeatures();
  const size_t L = static_cast<size_t>(labels_.size());
  const bool temporal = !previous.empty() && kt != 0.0;
  const float k = static_cast<float>(kt);
  for (int i = 0; i < nf; ++i) {
    const float* u = unary + i * L;
    float* th = theta_.data() + static_cast<size_t>(i) * stride_;
    layout_.gather(u, th, kInf);
    if (!temporal) continue;
    const int prev = previous[i];
    if (options_.simd) {
      simd::kernels().addTemporal(layout_.lanePoseA(), layout_.lanePoseB(), static_cast<int>(stride_),
                                  labels_.poseA(prev), labels_.poseB(prev), k, th);
    } else {
      for (size_t l = 0; l < L; ++l)
        th[layout_.lane(static_cast<int>(l))] += k * static_cast<float>(labels_.distance(static_cast<int>(l), prev));
    }
  }
  if (!options_.warmStart) resetMessages();
  BpFrameStats stats;
  const float fks = static_cast<float>(ks);
  if (ks != 0.0 && !graph_.edges.empty()) {
    for (int s = 0; s < options_.maxSweeps; ++s) {
      double change = 0.0;
      for (int i = 0; i < nf; ++i) sendMessages(i, fks, change, work_);
      for (int i = nf - 1; i >= 0; --i) sendMessages(i, fks, change, work_);
      stats.sweeps = s + 1;
      stats.change = change;
      if (visitor && !visitor->sweep(frameIndex, s, change)) throw Cancelled();
      if (change < options_.tolerance) {
        stats.converged = true;
        break;
      }
    }
  } else {
    // Without spatial coupling the beliefs are the unaries; stale messages from another k_s must not leak in.
    resetMessages();
    stats.converged = true;
  }
  labelsOut.resize(nf);
  std::vector<float> compact(options_.simd ? 0 : L);
  for (int i = 0; i < nf; ++i) {
    beliefLanes(i, work_.belief.data());
    if (options_.simd) {
      labelsOut[i] = simd::kernels().argminLabel(work_.belief.data(), layout_.labelOfLane(), static_cast<int>(stride_));
    } else {
      layout_.scatter(work_.belief.data(), compact.data());
      labelsOut[i] = static_cast<int>(std::min_element(compact.begin(), compact.end()) - compact.begin());
    }
  }
  return stats;
}

void solveIndependent(const float* unary, int numFeatures, int numLabels, std::vector<int>& labelsOut) {
  labelsOut.resize(numFeatures);
  for (int i = 0; i < numFeatures; ++i) {
    const float* u = unary + static_cast<size_t>(i) * numLabels;
    labelsOut[i] = static_cast<int>(std::min_element(u, u + numLabels) - u);
  }
}

}  // namespace blendmap::core
