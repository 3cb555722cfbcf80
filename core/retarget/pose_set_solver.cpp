#include "core/retarget/pose_set_solver.h"

#include <algorithm>
#include <numeric>

#include "core/math/bounded_qp.h"
#include "core/math/pose_set_qp.h"
#include "core/util/error.h"

namespace blendmap::core {

PoseSetSolver::PoseSetSolver(const PatchCostModel& costs, const FeatureGraph& graph) : costs_(costs), graph_(graph) {}

namespace {
// The Gram the frame uses for feature i (partial when samples are missing).
const Eigen::MatrixXf& gramOf(const PatchCostModel& c, const FrameProjection& f, int i) {
  return f.gram[i] < 0 ? c.gram(i) : f.partialGrams[f.gram[i]];
}

// Every k-subset of `poses` as a mask.
void kSubsets(const std::vector<int>& poses, int k, std::vector<uint64_t>& out) {
  const int n = static_cast<int>(poses.size());
  if (n < k) return;
  std::vector<int> idx(k);
  std::iota(idx.begin(), idx.end(), 0);
  while (true) {
    uint64_t m = 0;
    for (int q : idx) m |= uint64_t(1) << poses[q];
    out.push_back(m);
    int q = k - 1;
    while (q >= 0 && idx[q] == n - k + q) --q;
    if (q < 0) break;
    ++idx[q];
    for (int r = q + 1; r < k; ++r) idx[r] = idx[r - 1] + 1;
  }
}
}  // namespace

SetFrameCosts PoseSetSolver::frameCosts(const FrameProjection& frame, const std::vector<uint64_t>& previous,
                                        const PoseSetOptions& o) const {
  const int P = costs_.numPoses(), nf = costs_.numFeatures(), k = o.setSize;
  if (k < 2 || k > kMaxSetSize) throw Error("pose sets hold 2 to 6 poses (--set-size)");
  if (P > 64) throw Error("pose sets of more than two poses need a rig with at most 64 poses");
  if (P < k) throw Error("the rig has fewer poses than --set-size");
  const int C = std::clamp(o.candidatePoses, k, P);
  SetFrameCosts out;
  out.space.k = k;
  out.space.offsets.assign(1, 0);
  std::vector<uint64_t> cand;
  std::vector<int> top(P);
  Eigen::MatrixXd H(P, P);
  Eigen::VectorXd g(P), w, lo = Eigen::VectorXd::Zero(P), hi = Eigen::VectorXd::Ones(P);
  double Gs[kMaxSetSize * kMaxSetSize], bs[kMaxSetSize];
  int ps[kMaxSetSize];
  for (int i = 0; i < nf; ++i) {
    cand.clear();
    const float s = costs_.scale(frame, i);
    const Eigen::MatrixXf& G = gramOf(costs_, frame, i);
    const float* b = frame.b.col(i).data();
    if (s > 0.0f) {
      // 1. Rank poses by a bounded LSQ over all of them on this patch.
      H = G.cast<double>() * (2.0 * s);
      const double ridge = o.rankRidge * H.diagonal().mean();
      H.diagonal().array() += ridge;
      for (int p = 0; p < P; ++p) g[p] = 2.0 * s * b[p];
      w.resize(0);
      solveBoundedQp(H, g, lo, hi, w);
      std::vector<double> score(P);
      for (int p = 0; p < P; ++p) {
        const double gpp = G(p, p);
        // Explained energy; a tiny correlation term orders the poses the fit left at zero.
        score[p] = w[p] * w[p] * gpp + 1e-9 * (gpp > 0 ? std::max(0.0f, b[p]) * std::max(0.0f, b[p]) / gpp : 0.0);
      }
      std::iota(top.begin(), top.end(), 0);
      std::partial_sort(top.begin(), top.begin() + C, top.end(),
                        [&](int a, int c) { return score[a] > score[c] || (score[a] == score[c] && a < c); });
      std::vector<int> keep(top.begin(), top.begin() + C);
      std::sort(keep.begin(), keep.end());
      kSubsets(keep, k, cand);
    }
    if (o.keepPrevious && !previous.empty()) {
      if (previous[i]) cand.push_back(previous[i]);
      for (int j : graph_.neighbours[i])
        if (previous[j]) cand.push_back(previous[j]);
    }
    if (cand.empty()) cand.push_back((uint64_t(1) << k) - 1);  // nothing observed and no history: poses 0..k-1
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    for (uint64_t m : cand) {
      int q = 0;
      for (uint64_t x = m; x; x &= x - 1) ps[q++] = __builtin_ctzll(x);
      float cost = 0.0f;
      double wq[kMaxSetSize] = {};
      if (s > 0.0f) {
        for (int a = 0; a < k; ++a) {
          bs[a] = b[ps[a]];
          for (int c = 0; c < k; ++c) Gs[a * k + c] = G(ps[a], ps[c]);
        }
        const SetFit fit = fitPoseSet(k, Gs, bs, frame.c[i], o.domain);
        cost = static_cast<float>(s * fit.cost);
        std::copy(fit.w, fit.w + k, wq);
      }
      out.space.masks.push_back(m);
      out.unary.push_back(cost);
      for (int a = 0; a < k; ++a) out.weights.push_back(static_cast<float>(wq[a]));
    }
    out.space.offsets.push_back(static_cast<int>(out.space.masks.size()));
  }
  return out;
}

PoseSetWeights PoseSetSolver::solve(const SetFrameCosts& c, const std::vector<uint64_t>& previous, double ks, double kt,
                                    const BpOptions& bp, BpFrameStats* stats, double* energy, SolveVisitor* visitor,
                                    int frameIndex) const {
  const int nf = c.space.numFeatures(), k = c.space.k;
  std::vector<int> chosen(nf, 0);
  BpFrameStats st;
  if (ks > 0.0) {
    SetBpSolver solver(graph_, bp);
    st = solver.solveFrame(c.space, c.unary.data(), previous, ks, kt, chosen, visitor, frameIndex);
  } else {
    for (int i = 0; i < nf; ++i) {
      float best = std::numeric_limits<float>::infinity();
      for (int q = c.space.offsets[i]; q < c.space.offsets[i + 1]; ++q) {
        float v = c.unary[q];
        if (!previous.empty() && previous[i])
          v += static_cast<float>(kt) * setDistance(k, c.space.masks[q], previous[i]);
        if (v < best) best = v, chosen[i] = q - c.space.offsets[i];
      }
    }
    st.converged = true;
  }
  if (stats) *stats = st;
  if (energy) *energy = setFrameEnergy(c.space, graph_, c.unary.data(), chosen, previous, ks, kt);
  PoseSetWeights out;
  out.k = k;
  out.poses.resize(static_cast<size_t>(nf) * k);
  out.weights.resize(static_cast<size_t>(nf) * k);
  for (int i = 0; i < nf; ++i) {
    const int q = c.space.offsets[i] + chosen[i];
    int a = 0;
    for (uint64_t x = c.space.masks[q]; x; x &= x - 1) out.poses[static_cast<size_t>(i) * k + a++] = __builtin_ctzll(x);
    for (a = 0; a < k; ++a) out.weights[static_cast<size_t>(i) * k + a] = c.weights[static_cast<size_t>(q) * k + a];
  }
  return out;
}

}  // namespace blendmap::core
