#include "core/solve/bp_solver.h"

#include <algorithm>
#include <cmath>

#include "core/solve/bp_message.h"
#include "core/util/error.h"

namespace blendmap::core {

BpSolver::BpSolver(const LabelSet& labels, const FeatureGraph& graph, const BpOptions& options)
    : labels_(labels), graph_(graph), options_(options) {
  const int nf = graph.numFeatures();
  offset_.assign(nf + 1, 0);
  for (int i = 0; i < nf; ++i) offset_[i + 1] = offset_[i] + static_cast<int>(graph.neighbours[i].size());
  target_.resize(offset_[nf]);
  reverse_.resize(offset_[nf]);
  for (int i = 0; i < nf; ++i)
    for (int k = 0; k < static_cast<int>(graph.neighbours[i].size()); ++k) target_[offset_[i] + k] = graph.neighbours[i][k];
  for (int i = 0; i < nf; ++i)
    for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
      const int j = target_[e];
      const auto& nj = graph.neighbours[j];
      const int k = static_cast<int>(std::lower_bound(nj.begin(), nj.end(), i) - nj.begin());
      reverse_[e] = offset_[j] + k;
    }
  const size_t L = static_cast<size_t>(labels.size());
  messages_.assign(target_.size() * L, 0.0f);
  theta_.assign(static_cast<size_t>(nf) * L, 0.0f);
  belief_.resize(L);
  h_.resize(L);
  m_.resize(L);
  scratch_.resize(static_cast<size_t>(labels.numPoses()));
}

void BpSolver::resetMessages() { std::fill(messages_.begin(), messages_.end(), 0.0f); }

void BpSolver::setMessages(const std::vector<float>& m) {
  if (m.size() != messages_.size()) throw Error("internal: message state of a different graph");
  messages_ = m;
}

void BpSolver::beliefs(int i, float* out) const {
  const size_t L = static_cast<size_t>(labels_.size());
  std::copy(theta_.begin() + static_cast<long>(i * L), theta_.begin() + static_cast<long>((i + 1) * L), out);
  for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
    const float* in = messages_.data() + static_cast<size_t>(reverse_[e]) * L;
    for (size_t l = 0; l < L; ++l) out[l] += in[l];
  }
}

void BpSolver::sendMessages(int i, float ks, double& change) {
  if (offset_[i] == offset_[i + 1]) return;
  const size_t L = static_cast<size_t>(labels_.size());
  beliefs(i, belief_.data());
  const float lambda = static_cast<float>(options_.damping);
  for (int e = offset_[i]; e < offset_[i + 1]; ++e) {
    const float* in = messages_.data() + static_cast<size_t>(reverse_[e]) * L;
    for (size_t l = 0; l < L; ++l) h_[l] = belief_[l] - in[l];
    if (options_.fastMessages)
      fastMessage(labels_, h_.data(), ks, m_.data(), scratch_.data());
    else
      naiveMessage(labels_, h_.data(), ks, m_.data());
    float* out = messages_.data() + static_cast<size_t>(e) * L;
    float worst = 0.0f;
    if (lambda > 0.0f) {
      float mmin = std::numeric_limits<float>::infinity();
      for (size_t l = 0; l < L; ++l) {
        m_[l] = (1.0f - lambda) * m_[l] + lambda * out[l];
        mmin = std::min(mmin, m_[l]);
      }
      for (size_t l = 0; l < L; ++l) m_[l] -= mmin;
    }
    for (size_t l = 0; l < L; ++l) {
      worst = std::max(worst, std::fabs(m_[l] - out[l]));
      out[l] = m_[l];
    }
    change = std::max(change, static_cast<double>(worst));
  }
}

BpFrameStats BpSolver::solveFrame(const float* unary, const std::vector<int>& previous, double ks, double kt,
                                  std::vector<int>& labelsOut, SolveVisitor* visitor, int frameIndex) {
  const int nf = graph_.numFeatures();
  const size_t L = static_cast<size_t>(labels_.size());
  std::copy(unary, unary + nf * L, theta_.begin());
  if (!previous.empty() && kt != 0.0) {
    const float k = static_cast<float>(kt);
    for (int i = 0; i < nf; ++i) {
      float* th = theta_.data() + i * L;
      const int prev = previous[i];
      for (size_t l = 0; l < L; ++l) th[l] += k * static_cast<float>(labels_.distance(static_cast<int>(l), prev));
    }
  }
  if (!options_.warmStart) resetMessages();
  BpFrameStats stats;
  const float fks = static_cast<float>(ks);
  if (ks != 0.0 && !graph_.edges.empty()) {
    for (int s = 0; s < options_.maxSweeps; ++s) {
      double change = 0.0;
      for (int i = 0; i < nf; ++i) sendMessages(i, fks, change);
      for (int i = nf - 1; i >= 0; --i) sendMessages(i, fks, change);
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
  for (int i = 0; i < nf; ++i) {
    beliefs(i, belief_.data());
    labelsOut[i] = static_cast<int>(std::min_element(belief_.begin(), belief_.end()) - belief_.begin());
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
