#pragma once
// The causal per-frame energy of method.md ("Energy"):
//   F(T) = sum_i [ R_i(t_i) + k_t S(t_i, t'_i) ] + k_s sum_{ij in E} S(t_i, t_j)
// with t' the previous frame's labels (no temporal term on the first frame).

#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

struct EnergyTerms {
  double unary = 0, temporal = 0, spatial = 0;
  double total() const { return unary + temporal + spatial; }
};

/// `unary` is F by L row-major; `previous` may be empty (first frame). Temporal and spatial include k_t, k_s.
EnergyTerms frameEnergy(const LabelSet& labels, const FeatureGraph& graph, const float* unary,
                        const std::vector<int>& labelsOfFrame, const std::vector<int>& previous, double ks, double kt);

}  // namespace blendmap::core
