#pragma once
// Vertex adjacency of a polygon mesh, as compressed rows (CSR), with edge lengths on the neutral.
//
// Used for geodesic distances (Dijkstra along mesh edges), dense-mode feature graphs (mesh edges) and connected
// components (markers belong on the skin, not on the teeth). The edges are PolygonMesh's (polygon_mesh.h), so the
// edges of non-manifold faces are there too; the rows are flat because Dijkstra walks them millions of times.

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace blendmap::core {

class PolygonMesh;

struct MeshTopology {
  std::vector<int> offsets;     ///< #V+1
  std::vector<int> neighbours;  ///< adjacent vertices of v: neighbours[offsets[v] .. offsets[v+1]), sorted
  std::vector<double> lengths;  ///< edge lengths on the neutral, parallel to neighbours

  int numVertices() const { return static_cast<int>(offsets.size()) - 1; }
  /// Undirected edges (u < v) in ascending order.
  std::vector<std::pair<int, int>> edges() const;
  /// Component id per vertex (0 = largest component), and the number of components.
  std::vector<int> components(int* count = nullptr) const;
};

/// Adjacency of `mesh` with edge lengths measured on `vertices` (#V by 3, rig units).
MeshTopology buildMeshTopology(const PolygonMesh& mesh, const Eigen::MatrixXd& vertices);
/// Adjacency of a polygon mesh: `vertices` #V by 3; face f uses faceIndices[faceOffsets[f] .. faceOffsets[f+1]).
MeshTopology buildMeshTopology(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
                               const std::vector<int>& faceIndices);

/// Multi-source Dijkstra along mesh edges. Returns the distance (rig units) and the index into `sources` of the
/// nearest source for each vertex (-1 and +inf where unreachable or farther than `maxDistance`).
void geodesicVoronoi(const MeshTopology& topo, const std::vector<int>& sources, std::vector<double>& distance,
                     std::vector<int>& owner, double maxDistance = std::numeric_limits<double>::infinity());

}  // namespace blendmap::core
