#pragma once
// The directed edges of a feature graph in compressed-row form: the layout BP keeps its messages in. Each undirected
// edge {i, j} becomes two directed edges, i -> j and j -> i; a message lives on a directed edge.

#include <vector>

#include "core/model/feature_graph.h"

namespace blendmap::core {

struct DirectedEdges {
  /// Outgoing edges of feature i are offset[i] .. offset[i+1] - 1, in the order of graph.neighbours[i] (#F + 1).
  std::vector<int> offset;
  /// Head of each directed edge: edge offset[i] + k runs from i to graph.neighbours[i][k] (2|E|).
  std::vector<int> target;
  /// The opposite directed edge of each (2|E|): the edge from target[e] back to its tail.
  std::vector<int> reverse;

  DirectedEdges() = default;
  /// Needs sorted, symmetric neighbour lists (as every FeatureGraph builder makes them).
  explicit DirectedEdges(const FeatureGraph& graph);
  int size() const { return static_cast<int>(target.size()); }
};

}  // namespace blendmap::core
