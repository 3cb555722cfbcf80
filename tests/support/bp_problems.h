#pragma once
// Small pose-pair problems and their exact solution by enumeration: the oracles of the BP suites (bp_solver_test,
// pruned_bp_test). Unaries uniform in [0, 1], graphs as edge lists.

#include <cmath>
#include <functional>
#include <numeric>
#include <vector>

#include "support/oracles.h"

namespace blendmap::test {

using Edges = std::vector<std::pair<int, int>>;

struct Optimum {
  double energy = INFINITY;
  std::vector<int> labels;
  double secondGap = 0;  ///< energy of the best labelling that differs from `labels` anywhere, minus `energy`
};

// Exhaustive minimisation of the energy: depth-first over features with the energy accumulated incrementally (each
// edge is charged when its later endpoint is assigned). Also finds the runner-up, so ties can be recognised.
inline Optimum bruteForce(int numPoses, int F, const Edges& edges, const std::vector<float>& unary,
                          const std::vector<int>& previous, double ks, double kt) {
  const auto pairs = enumeratePosePairs(numPoses);
  const int L = static_cast<int>(pairs.size());
  std::vector<std::vector<int>> earlier(F);
  for (const auto& [i, j] : edges) earlier[std::max(i, j)].push_back(std::min(i, j));
  std::vector<int> t(F);
  double best = INFINITY, second = INFINITY;
  std::vector<int> bestLabels;
  std::function<void(int, double)> go = [&](int i, double e) {
    if (e >= second) return;  // neither best nor runner-up can come from here (all terms are >= 0 when unary >= 0)
    if (i == F) {
      if (e < best) {
        second = best;
        best = e;
        bestLabels = t;
      } else if (e < second) {
        second = e;
      }
      return;
    }
    for (int l = 0; l < L; ++l) {
      t[i] = l;
      double d = unary[static_cast<size_t>(i) * L + l];
      if (!previous.empty()) d += kt * poseSetDistance(pairs[l], pairs[previous[i]]);
      for (int j : earlier[i]) d += ks * poseSetDistance(pairs[l], pairs[t[j]]);
      go(i + 1, e + d);
    }
  };
  go(0, 0.0);
  return {best, bestLabels, second - best};
}

inline std::vector<float> randomUnary(Rng& rng, int F, int L) {
  std::vector<float> u(static_cast<size_t>(F) * L);
  for (float& x : u) x = static_cast<float>(rng.uniform(0.0, 1.0));
  return u;
}

inline std::vector<int> randomLabels(Rng& rng, int F, int L) {
  std::vector<int> t(F);
  for (int& x : t) x = rng.integer(0, L - 1);
  return t;
}

// Random tree on F nodes (each node attaches to a random earlier one), with node indices shuffled so that the
// solver's index-order sweeps do not follow the tree.
inline Edges randomTree(Rng& rng, int F, bool shuffle) {
  std::vector<int> perm(F);
  std::iota(perm.begin(), perm.end(), 0);
  if (shuffle)
    for (int i = F - 1; i > 0; --i) std::swap(perm[i], perm[rng.integer(0, i)]);
  Edges e;
  for (int i = 1; i < F; ++i) e.emplace_back(perm[i], perm[rng.integer(0, i - 1)]);
  return e;
}

inline Edges chain(int F, const std::vector<int>& order) {
  Edges e;
  for (int i = 0; i + 1 < F; ++i) e.emplace_back(order[i], order[i + 1]);
  return e;
}

inline Edges star(int F) {
  Edges e;
  for (int i = 1; i < F; ++i) e.emplace_back(0, i);
  return e;
}

inline Edges cycle(int F) {
  Edges e = chain(F, [&] {
    std::vector<int> o(F);
    std::iota(o.begin(), o.end(), 0);
    return o;
  }());
  e.emplace_back(F - 1, 0);
  return e;
}

inline Edges grid(int rows, int cols) {
  Edges e;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < cols) e.emplace_back(r * cols + c, r * cols + c + 1);
      if (r + 1 < rows) e.emplace_back(r * cols + c, (r + 1) * cols + c);
    }
  return e;
}

}  // namespace blendmap::test
