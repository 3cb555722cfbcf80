#include "core/solve/pruned_bp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/solve/bp_sweeps.h"
#include "core/util/error.h"

namespace blendmap::core {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

PrunedBpSolver::PrunedBpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options)
    : labels_(labels), graph_(graph), options_(options), edges_(graph) {
  lists_.offsets.assign(graph.numFeatures() + 1, 0);
  msgOffset_.assign(edges_.target.size() + 1, 0);
  lookup_.assign(labels.size(), kInf);
  A_.assign(labels.numPoses(), kInf);
}

void PrunedBpSolver::resetMessages() {
  std::fill(messages_.begin(), messages_.end(), 0.0f);
}

size_t PrunedBpSolver::memoryBytes() const {
  return lists_.bytes() + (msgOffset_.size()) * sizeof(size_t) +
         (messages_.size() + theta_.size() + lookup_.size() + A_.size() + belief_.size() + h_.size()) * sizeof(float);
}

void PrunedBpSolver::remapMessages(const CandidateLabels& next) {
  const int ne = edges_.size();
  // The previous frame's buffers are reused: a fresh allocation per frame (186 MB of messages on the dense ICT graph
  // with exact lists) costs more in page faults than the messages themselves.
  std::vector<size_t>& offset = spareOffset_;
  offset.assign(ne + 1, 0);
  for (int e = 0; e < ne; ++e) offset[e + 1] = offset[e] + static_cast<size_t>(next.size(edges_.target[e]));
  std::vector<float>& m = spareMessages_;
  const bool warm = options_.warmStart && !messages_.empty();
  if (warm)
    m.resize(offset[ne]);  // every entry is written below
  else
    m.assign(offset[ne], 0.0f);
  if (warm) {
    for (int e = 0; e < ne; ++e) {
      const int j = edges_.target[e];
      const int* oldL = lists_.labels.data() + lists_.offsets[j];
      const int oldN = lists_.size(j);
      const float* oldM = messages_.data() + msgOffset_[e];
      float fill = 0.0f;
      for (int k = 0; k < oldN; ++k) fill = std::max(fill, oldM[k]);
      const int* newL = next.labels.data() + next.offsets[j];
      float* out = m.data() + offset[e];
      for (int k = 0, o = 0; k < next.size(j); ++k) {
        while (o < oldN && oldL[o] < newL[k]) ++o;
        out[k] = o < oldN && oldL[o] == newL[k] ? oldM[o] : fill;
      }
    }
  }
  std::swap(messages_, m);
  std::swap(msgOffset_, offset);
  lists_.offsets = next.offsets;
  lists_.labels = next.labels;
}

void PrunedBpSolver::belief(int i, float* out) const {
  const int n = lists_.size(i);
  const float* th = theta_.data() + lists_.offsets[i];
  std::copy(th, th + n, out);
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    const float* in = messages_.data() + msgOffset_[edges_.reverse[e]];
    for (int k = 0; k < n; ++k) out[k] += in[k];
  }
}

void PrunedBpSolver::sendMessages(int i, float ks, double& change) {
  if (edges_.offset[i] == edges_.offset[i + 1]) return;
  // Only messages whose inputs changed since they were last sent (BpOptions::skipUnchanged): the others would come
  // out the same.
  bool any = !options_.skipUnchanged;
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1] && !any; ++e) any = dirty_[e] != 0;
  if (!any) return;
  const int n = lists_.size(i);
  const int* li = lists_.labels.data() + lists_.offsets[i];
  belief(i, belief_.data());
  const float lambda = static_cast<float>(options_.damping);
  const auto& pa = labels_.posesA();
  const auto& pb = labels_.posesB();
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    if (options_.skipUnchanged && !dirty_[e]) continue;
    dirty_[e] = 0;
    ++sent_;
    const float* back = messages_.data() + msgOffset_[edges_.reverse[e]];
    float hmin = kInf;
    for (int k = 0; k < n; ++k) {
      const float h = belief_[k] - back[k];
      h_[k] = h;
      hmin = std::min(hmin, h);
      const int l = li[k];
      lookup_[l] = h;
      A_[pa[l]] = std::min(A_[pa[l]], h);
      A_[pb[l]] = std::min(A_[pb[l]], h);
    }
    const int j = edges_.target[e];
    const int* lj = lists_.labels.data() + lists_.offsets[j];
    float* m = messages_.data() + msgOffset_[e];
    const float far = 2.0f * ks + hmin;
    float worst = 0.0f, mmin = kInf;
    for (int k = 0; k < lists_.size(j); ++k) {
      const int t = lj[k];
      float v = std::min(lookup_[t], std::min(far, ks + std::min(A_[pa[t]], A_[pb[t]]))) - hmin;
      if (lambda > 0.0f) v = (1.0f - lambda) * v + lambda * m[k];
      mmin = std::min(mmin, v);
      worst = std::max(worst, std::fabs(v - m[k]));
      m[k] = v;
    }
    if (lambda > 0.0f && mmin > 0.0f && std::isfinite(mmin)) {
      // A damped message is renormalised over the list (the unpruned solve would use all labels: not exact then).
      for (int k = 0; k < lists_.size(j); ++k) m[k] -= mmin;
    }
    for (int k = 0; k < n; ++k) {
      const int l = li[k];
      lookup_[l] = kInf;
      A_[pa[l]] = kInf;
      A_[pb[l]] = kInf;
    }
    if (worst > 0.0f)  // every message j sends has a new input
      for (int f = edges_.offset[j]; f < edges_.offset[j + 1]; ++f) dirty_[f] = 1;
    change = std::max(change, static_cast<double>(worst));
  }
}

BpFrameStats PrunedBpSolver::solveFrame(const CandidateLabels& candidates, const std::vector<int>& previous, double ks,
                                        double kt, std::vector<int>& labelsOut, SolveVisitor* visitor, int frameIndex) {
  const int nf = graph_.numFeatures();
  if (candidates.numFeatures() != nf) throw Error("internal: candidate lists for another graph");
  remapMessages(candidates);
  theta_ = candidates.unary;
  const bool temporal = !previous.empty() && kt != 0.0;
  size_t widest = 0;
  for (int i = 0; i < nf; ++i) {
    widest = std::max(widest, static_cast<size_t>(candidates.size(i)));
    if (!temporal) continue;
    const int prev = previous[i];
    for (int k = candidates.offsets[i]; k < candidates.offsets[i + 1]; ++k)
      theta_[k] += static_cast<float>(kt) * static_cast<float>(labels_.distance(candidates.labels[k], prev));
  }
  belief_.resize(widest);
  h_.resize(widest);
  BpFrameStats stats;
  const float fks = static_cast<float>(ks);
  if (ks != 0.0 && !graph_.edges.empty()) {
    sent_ = 0;
    dirty_.assign(edges_.target.size(), 1);  // theta changed: every message has new inputs
    runBpSweeps(options_, frameIndex, visitor, stats, [&](bool forward) {
      double change = 0.0;
      if (forward)
        for (int i = 0; i < nf; ++i) sendMessages(i, fks, change);
      else
        for (int i = nf - 1; i >= 0; --i) sendMessages(i, fks, change);
      return change;
    });
    stats.messages = sent_;
    stats.sweepThreads = 1;
  } else {
    resetMessages();
    stats.converged = true;
  }
  labelsOut.resize(nf);
  for (int i = 0; i < nf; ++i) {
    belief(i, belief_.data());
    int best = -1;
    for (int k = 0; k < candidates.size(i); ++k)
      if (!std::isnan(belief_[k]) && (best < 0 || belief_[k] < belief_[best])) best = k;
    labelsOut[i] = best < 0 ? -1 : candidates.labels[candidates.offsets[i] + best];
  }
  for (int i = 0; i < nf; ++i)
    if (!labels_.valid(labelsOut[i])) {
      resetMessages();
      requireValidLabel(labels_, labelsOut[i], i, frameIndex);
    }
  return stats;
}

}  // namespace blendmap::core
