#pragma once
// A certificate for a frame's solve (issue 14, part 2): a lower bound on the optimum of method.md's causal frame
// energy by dual decomposition into spanning trees, so a report can say how far BP's energy E can be from optimal:
// the relative gap (E - LB) / E.
//
// The graph's edges are covered by spanning forests T_1..T_K (built greedily, each preferring edges no earlier
// forest holds, until every edge is in one). Edge e, in c_e forests, carries k_s / c_e in each; feature i's unary
// theta_i (data + temporal) is split as theta_i / K + lambda_{k,i} with sum_k lambda_{k,i} = 0. Then
//   E(x) = sum_k E_k(x)  for every labelling x,  so  LB(lambda) = sum_k min_x E_k(x) <= min_x E(x),
// and each min_x E_k is exact by dynamic programming on the forest (leaves to roots, method.md's O(L + n) message).
// Projected subgradient ascent on lambda (Komodakis, Paragios & Tziritas 2007; Polyak steps towards the solve's own
// energy) tightens the bound; the best bound over the iterations is returned. On a tree (K = 1) the first bound is
// the optimum itself.

#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

struct LowerBoundOptions {
  /// Subgradient iterations after the plain decomposition (0: the plain decomposition's bound only).
  int iterations = 30;
  /// Stop once the relative gap to the target energy falls below this.
  double gapTolerance = 1e-4;
};

struct LowerBoundResult {
  double bound = 0.0;  ///< the lower bound (normalised cost units, like the energy)
  int forests = 0;     ///< spanning forests the edges were covered by
  int iterations = 0;  ///< subgradient iterations run
  /// (energy - bound) / energy for the target energy given (0 when the energy is 0).
  double relativeGap(double energy) const { return energy > 0 ? std::max(0.0, (energy - bound) / energy) : 0.0; }
};

class TreeBound {
 public:
  /// Covers `graph`'s edges by spanning forests once (a stateful object: build it per graph, reuse per frame).
  TreeBound(const LabelSet& labels, const FeatureGraph& graph);

  /// The bound for one frame: `unary` F by L row-major, `previous` frame f-1's labels or empty, k_s, k_t as in the
  /// energy. `target` is the energy of a labelling the caller has (the solve's), used for Polyak steps and the stop.
  LowerBoundResult bound(const float* unary, const std::vector<int>& previous, double ks, double kt, double target,
                         const LowerBoundOptions& options = {}) const;

  int numForests() const { return static_cast<int>(forests_.size()); }

 private:
  /// One spanning forest: features in an order where each comes after its parent; parent -1 for roots.
  struct Forest {
    std::vector<int> order, parent;
    std::vector<double> weight;  ///< per feature: k_s share of the edge to its parent (multiplied by k_s later)
  };
  /// min_x of one forest's energy with node potentials `phi` (F by L); writes the minimiser to `x`.
  double solveForest(const Forest& t, const std::vector<double>& phi, double ks, std::vector<int>& x) const;
  const LabelSet& labels_;
  const FeatureGraph& graph_;
  std::vector<Forest> forests_;
};

}  // namespace blendmap::core
