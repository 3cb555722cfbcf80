#include "core/solve/set_bp.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "core/solve/bp_sweeps.h"
#include "core/util/error.h"

namespace blendmap::core {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
inline size_t slot(uint64_t key, size_t mask) {
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 17) & mask;
}
}  // namespace

float fastSetMessage(int k, const uint64_t* from, const float* h, int nFrom, const uint64_t* to, int nTo, float ks,
                     float* m, SubsetTable& t, bool normalise) {
  size_t cap = 16;
  const size_t need = 2 * static_cast<size_t>(nFrom) * ((size_t(1) << k) - 1);
  while (cap < need) cap <<= 1;
  t.keys.assign(cap, 0);
  t.values.resize(cap);
  const size_t cmask = cap - 1;
  float hmin = kInf;
  for (int s = 0; s < nFrom; ++s) {
    const float v = h[s];
    hmin = std::min(hmin, v);
    const uint64_t full = from[s];
    for (uint64_t u = full; u; u = (u - 1) & full) {  // every non-empty subset of the sending label
      size_t at = slot(u, cmask);
      while (t.keys[at] != 0 && t.keys[at] != u) at = (at + 1) & cmask;
      if (t.keys[at] == 0)
        t.keys[at] = u, t.values[at] = v;
      else
        t.values[at] = std::min(t.values[at], v);
    }
  }
  const float far = hmin + ks * static_cast<float>(k);
  float mmin = kInf;
  for (int q = 0; q < nTo; ++q) {
    float best = far;
    const uint64_t full = to[q];
    for (uint64_t u = full; u; u = (u - 1) & full) {
      size_t at = slot(u, cmask);
      while (t.keys[at] != 0 && t.keys[at] != u) at = (at + 1) & cmask;
      if (t.keys[at] == 0) continue;
      best = std::min(best, t.values[at] + ks * static_cast<float>(k - __builtin_popcountll(u)));
    }
    m[q] = best;
    mmin = std::min(mmin, best);
  }
  if (normalise)
    for (int q = 0; q < nTo; ++q) m[q] -= mmin;
  return mmin;
}

float naiveSetMessage(int k, const uint64_t* from, const float* h, int nFrom, const uint64_t* to, int nTo, float ks,
                      float* m, bool normalise) {
  float mmin = kInf;
  for (int q = 0; q < nTo; ++q) {
    float best = kInf;
    for (int s = 0; s < nFrom; ++s)
      best = std::min(best, h[s] + ks * static_cast<float>(setDistance(k, from[s], to[q])));
    m[q] = best;
    mmin = std::min(mmin, best);
  }
  if (normalise)
    for (int q = 0; q < nTo; ++q) m[q] -= mmin;
  return mmin;
}

SetBpSolver::SetBpSolver(const FeatureGraph& graph, const BpOptions& options)
    : graph_(graph), options_(options), edges_(graph) {}

void SetBpSolver::beliefs(int i, float* out) const {
  const int K = space_->size(i);
  const float* th = theta_.data() + space_->offsets[i];
  std::copy(th, th + K, out);
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    const float* in = messages_.data() + msgOffset_[edges_.reverse[e]];
    for (int q = 0; q < K; ++q) out[q] += in[q];
  }
}

void SetBpSolver::sendMessages(int i, float ks, double& change) {
  if (edges_.offset[i] == edges_.offset[i + 1]) return;
  const int K = space_->size(i);
  beliefs(i, belief_.data());
  const float lambda = static_cast<float>(options_.damping);
  const uint64_t* from = space_->masks.data() + space_->offsets[i];
  for (int e = edges_.offset[i]; e < edges_.offset[i + 1]; ++e) {
    const int j = edges_.target[e];
    const float* in = messages_.data() + msgOffset_[edges_.reverse[e]];
    for (int q = 0; q < K; ++q) h_[q] = belief_[q] - in[q];
    const int Kj = space_->size(j);
    const uint64_t* to = space_->masks.data() + space_->offsets[j];
    if (options_.fastMessages)
      fastSetMessage(space_->k, from, h_.data(), K, to, Kj, ks, m_.data(), table_);
    else
      naiveSetMessage(space_->k, from, h_.data(), K, to, Kj, ks, m_.data());
    float* out = messages_.data() + msgOffset_[e];
    if (lambda > 0.0f) {
      float mmin = kInf;
      for (int q = 0; q < Kj; ++q) mmin = std::min(mmin, m_[q] = (1.0f - lambda) * m_[q] + lambda * out[q]);
      for (int q = 0; q < Kj; ++q) m_[q] -= mmin;
    }
    float worst = 0.0f;
    for (int q = 0; q < Kj; ++q) {
      worst = std::max(worst, std::fabs(m_[q] - out[q]));
      out[q] = m_[q];
    }
    change = std::max(change, static_cast<double>(worst));
  }
}

BpFrameStats SetBpSolver::solveFrame(const SetLabelSpace& space, const float* unary,
                                     const std::vector<uint64_t>& previous, double ks, double kt,
                                     std::vector<int>& chosen, SolveVisitor* visitor, int frameIndex) {
  const int nf = graph_.numFeatures();
  if (space.numFeatures() != nf) throw Error("internal: a label space for another graph");
  space_ = &space;
  const size_t total = space.masks.size();
  theta_.assign(unary, unary + total);
  if (!previous.empty() && kt != 0.0)
    for (int i = 0; i < nf; ++i) {
      if (previous[i] == 0) continue;
      for (int q = space.offsets[i]; q < space.offsets[i + 1]; ++q)
        theta_[q] += static_cast<float>(kt) * static_cast<float>(setDistance(space.k, space.masks[q], previous[i]));
    }
  msgOffset_.resize(edges_.target.size());
  size_t at = 0;
  int maxK = 1;
  for (size_t e = 0; e < edges_.target.size(); ++e) {
    msgOffset_[e] = at;
    at += static_cast<size_t>(space.size(edges_.target[e]));
  }
  for (int i = 0; i < nf; ++i) maxK = std::max(maxK, space.size(i));
  messages_.assign(at, 0.0f);
  belief_.resize(maxK);
  h_.resize(maxK);
  m_.resize(maxK);
  BpFrameStats stats;
  if (ks != 0.0 && !graph_.edges.empty()) {
    const float fks = static_cast<float>(ks);
    runBpSweeps(options_, frameIndex, visitor, stats, [&](bool forward) {
      double change = 0.0;
      for (int k = 0; k < nf; ++k) sendMessages(forward ? k : nf - 1 - k, fks, change);
      return change;
    });
  } else {
    stats.converged = true;
  }
  chosen.resize(nf);
  for (int i = 0; i < nf; ++i) {
    beliefs(i, belief_.data());
    const auto best = std::min_element(belief_.begin(), belief_.begin() + space.size(i));
    if (space.size(i) > 0 && std::isnan(*best)) {
      // NaN beliefs (non-finite costs) would pick an arbitrary set: stop, as BpSolver does (model/label_set.h).
      space_ = nullptr;
      assert(!"SetBpSolver: non-finite beliefs");
      throw Error("internal: no valid pose set for feature " + std::to_string(i) + " at frame index " +
                  std::to_string(frameIndex) +
                  ": its costs are not finite. The take or rig probably holds an absurd value; please report this "
                  "with the input files");
    }
    chosen[i] = static_cast<int>(best - belief_.begin());
  }
  space_ = nullptr;
  return stats;
}

double setFrameEnergy(const SetLabelSpace& space, const FeatureGraph& graph, const float* unary,
                      const std::vector<int>& chosen, const std::vector<uint64_t>& previous, double ks, double kt) {
  double e = 0.0;
  auto maskOf = [&](int i) { return space.masks[space.offsets[i] + chosen[i]]; };
  for (int i = 0; i < space.numFeatures(); ++i) {
    e += unary[space.offsets[i] + chosen[i]];
    if (!previous.empty() && previous[i] != 0) e += kt * setDistance(space.k, maskOf(i), previous[i]);
  }
  for (const auto& [i, j] : graph.edges) e += ks * setDistance(space.k, maskOf(i), maskOf(j));
  return e;
}

}  // namespace blendmap::core
