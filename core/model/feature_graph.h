#pragma once
// The graph E over features (method.md, "Feature graph and patches") and each feature's patch N_i.
//
// Kinds: geodesic Voronoi adjacency (features whose geodesic Voronoi cells on the neutral mesh touch: the natural
// "neighbouring features on the rig surface", and it does not bridge the lips the way Euclidean neighbours do),
// k-nearest neighbours on the neutral (symmetrised), or mesh edges (dense mode, every vertex a feature).

#include <string>
#include <utility>
#include <vector>

#include "core/formats/rig.h"
#include "core/mesh/mesh_topology.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class GraphKind { GeodesicVoronoi, KNearest, MeshEdges };

/// The names of GraphKind (--graph, presets, report.json's graph.kind); "voronoi" is still read.
inline constexpr EnumNames<GraphKind, 4> kGraphKindNames{"graph kind",
                                                         {{
                                                             {GraphKind::GeodesicVoronoi, "geodesic"},
                                                             {GraphKind::KNearest, "knn"},
                                                             {GraphKind::MeshEdges, "mesh"},
                                                             {GraphKind::GeodesicVoronoi, "voronoi", EnumAlias::Yes},
                                                         }}};

struct FeatureGraphOptions {
  /// How neighbours are found.
  GraphKind kind = GraphKind::GeodesicVoronoi;
  /// Neighbours per feature for KNearest (before symmetrising); also the fallback that connects features whose
  /// Voronoi cell touches no other (a marker alone on a separate mesh part).
  int k = 6;
  /// Every feature gets at least this many neighbours (added from the nearest features), so each patch constrains
  /// more than one marker.
  int minNeighbours = 2;
};

struct FeatureGraph {
  std::vector<std::pair<int, int>> edges;    ///< undirected, i < j, ascending
  std::vector<std::vector<int>> neighbours;  ///< per feature, ascending
  int numFeatures() const { return static_cast<int>(neighbours.size()); }
  /// Patch N_i: i itself first, then its neighbours.
  std::vector<int> patch(int i) const;
};

/// `featureVertices[i]` is the rig vertex of feature i. `topology` is needed for geodesic and mesh-edge graphs.
FeatureGraph buildFeatureGraph(const Rig& rig, const MeshTopology& topology, const std::vector<int>& featureVertices,
                               const FeatureGraphOptions& options = {});

/// Builds the adjacency lists from an edge list (dedupes, drops self loops); used by tests and by the builders.
FeatureGraph graphFromEdges(int numFeatures, std::vector<std::pair<int, int>> edges);

inline std::string graphKindName(GraphKind kind) {
  return kGraphKindNames.str(kind);
}
/// Throws Error listing the accepted names for an unknown one.
inline GraphKind parseGraphKind(const std::string& name) {
  return kGraphKindNames.parse(name);
}

}  // namespace blendmap::core
