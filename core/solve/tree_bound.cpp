#include "core/solve/tree_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace blendmap::core {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

int findRoot(std::vector<int>& up, int i) {
  while (up[i] != i) i = up[i] = up[up[i]];
  return i;
}
}  // namespace

TreeBound::TreeBound(const LabelSet& labels, const FeatureGraph& graph) : labels_(labels), graph_(graph) {
  const int nf = graph.numFeatures();
  const auto& edges = graph.edges;
  std::vector<int> uses(edges.size(), 0);
  std::vector<std::vector<char>> inForest;
  // Greedy cover: each forest takes the edges no forest holds yet first (Kruskal's union-find), then fills up with
  // covered ones so that it spans; stop when every edge is in some forest.
  while (inForest.empty() || std::find(uses.begin(), uses.end(), 0) != uses.end()) {
    std::vector<int> up(nf);
    std::iota(up.begin(), up.end(), 0);
    std::vector<char> take(edges.size(), 0);
    for (int pass = 0; pass < 2; ++pass)
      for (size_t e = 0; e < edges.size(); ++e) {
        if ((uses[e] == 0) != (pass == 0)) continue;
        const int a = findRoot(up, edges[e].first), b = findRoot(up, edges[e].second);
        if (a == b) continue;
        up[a] = b;
        take[e] = 1;
      }
    // The first pass always takes an uncovered edge (a fresh forest has no cycle yet), so this terminates.
    for (size_t e = 0; e < edges.size(); ++e) uses[e] += take[e];
    inForest.push_back(std::move(take));
  }
  for (const std::vector<char>& take : inForest) {
    std::vector<std::vector<std::pair<int, double>>> adj(nf);
    for (size_t e = 0; e < edges.size(); ++e)
      if (take[e]) {
        const double w = 1.0 / uses[e];
        adj[edges[e].first].emplace_back(edges[e].second, w);
        adj[edges[e].second].emplace_back(edges[e].first, w);
      }
    Forest t;
    t.parent.assign(nf, -2);
    t.weight.assign(nf, 0.0);
    for (int r = 0; r < nf; ++r) {
      if (t.parent[r] != -2) continue;
      t.parent[r] = -1;
      t.order.push_back(r);
      for (size_t q = t.order.size() - 1; q < t.order.size(); ++q) {  // breadth first from r
        const int i = t.order[q];
        for (auto [j, w] : adj[i])
          if (t.parent[j] == -2) {
            t.parent[j] = i;
            t.weight[j] = w;
            t.order.push_back(j);
          }
      }
    }
    forests_.push_back(std::move(t));
  }
}

double TreeBound::solveForest(const Forest& t, const std::vector<double>& phi, double ks, std::vector<int>& x) const {
  const int nf = graph_.numFeatures(), L = labels_.size(), P = labels_.numPoses();
  std::vector<double> h(phi);  // h_i = phi_i + messages from i's children, filled leaves first
  std::vector<double> A(P);
  for (int q = nf - 1; q >= 0; --q) {
    const int i = t.order[q], p = t.parent[i];
    if (p < 0) continue;
    // m(t) = min_s [h_i(s) + w S(s, t)] = min(h_i(t), w + min(A[a], A[b]), 2w + min h_i), added to the parent.
    const double w = ks * t.weight[i];
    const double* hi = h.data() + static_cast<size_t>(i) * L;
    std::fill(A.begin(), A.end(), kInf);
    double hmin = kInf;
    for (int l = 0; l < L; ++l) {
      hmin = std::min(hmin, hi[l]);
      A[labels_.poseA(l)] = std::min(A[labels_.poseA(l)], hi[l]);
      A[labels_.poseB(l)] = std::min(A[labels_.poseB(l)], hi[l]);
    }
    double* hp = h.data() + static_cast<size_t>(p) * L;
    for (int l = 0; l < L; ++l)
      hp[l] += std::min({hi[l], w + std::min(A[labels_.poseA(l)], A[labels_.poseB(l)]), 2.0 * w + hmin});
  }
  // Roots take their argmin; each child the best label given its parent's.
  x.assign(nf, 0);
  double total = 0.0;
  for (int q = 0; q < nf; ++q) {
    const int i = t.order[q], p = t.parent[i];
    const double* hi = h.data() + static_cast<size_t>(i) * L;
    double best = kInf;
    for (int l = 0; l < L; ++l) {
      const double v = hi[l] + (p >= 0 ? ks * t.weight[i] * labels_.distance(l, x[p]) : 0.0);
      if (v < best) best = v, x[i] = l;
    }
    if (p < 0) total += best;
  }
  return total;
}

LowerBoundResult TreeBound::bound(const float* unary, const std::vector<int>& previous, double ks, double kt,
                                  double target, const LowerBoundOptions& options) const {
  const int nf = graph_.numFeatures(), L = labels_.size(), K = numForests();
  const size_t n = static_cast<size_t>(nf) * L;
  std::vector<double> theta(n);
  for (int i = 0; i < nf; ++i)
    for (int l = 0; l < L; ++l) {
      const size_t k = static_cast<size_t>(i) * L + l;
      theta[k] = unary[k] + (previous.empty() ? 0.0 : kt * labels_.distance(l, previous[i]));
    }
  LowerBoundResult out;
  out.forests = K;
  out.bound = -kInf;
  std::vector<std::vector<double>> lambda(K, std::vector<double>(n, 0.0));
  std::vector<std::vector<int>> x(K);
  std::vector<double> phi(n);
  for (int it = 0; it <= options.iterations; ++it) {
    double value = 0.0;
    for (int k = 0; k < K; ++k) {
      for (size_t q = 0; q < n; ++q) phi[q] = theta[q] / K + lambda[k][q];
      value += solveForest(forests_[k], phi, ks, x[k]);
    }
    out.bound = std::max(out.bound, value);
    out.iterations = it;
    if (K == 1 || it == options.iterations) break;
    if (target - out.bound <= options.gapTolerance * std::fabs(target)) break;
    // Subgradient: g_{k,i}(l) = [x_{k,i} = l] - (1/K) sum_k' [x_{k',i} = l]; it sums to 0 over k, as lambda must.
    // Only features where the forests disagree have one.
    std::vector<std::pair<size_t, double>> g;  // (index into lambda[k] for forest k = entry / n, value)
    std::map<int, int> count;
    double norm2 = 0.0;
    for (int i = 0; i < nf; ++i) {
      count.clear();
      for (int k = 0; k < K; ++k) ++count[x[k][i]];
      if (count.size() == 1) continue;
      for (int k = 0; k < K; ++k)
        for (auto [l, c] : count) {
          const double v = (x[k][i] == l ? 1.0 : 0.0) - static_cast<double>(c) / K;
          g.emplace_back(static_cast<size_t>(k) * n + static_cast<size_t>(i) * L + l, v);
          norm2 += v * v;
        }
    }
    if (norm2 == 0.0) break;  // every forest picks the same labelling: it is optimal and the bound is tight
    const double step = std::max(target - value, 1e-3 * std::fabs(target) + 1e-9) / norm2;
    for (auto [at, v] : g) lambda[at / n][at % n] += step * v;
  }
  return out;
}

}  // namespace blendmap::core
