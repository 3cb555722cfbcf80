#pragma once
// The rig's polygon mesh as a halfedge mesh, for the questions a halfedge mesh answers: one-rings, undirected edges,
// boundaries, and which faces are not manifold.
//
// Faces come in the rig's compressed layout (core/formats/rig.h): face f uses faceIndices[faceOffsets[f] ..
// faceOffsets[f+1]). They are added one by one to an OpenMesh polygon mesh (an implementation detail: no header
// includes OpenMesh). A face that OpenMesh refuses as it is — one of its edges already has a face on that side (an
// edge shared by three faces, or a neighbour wound the other way), a corner that would join fans that cannot be
// ordered, or a corner repeated within the face — is *refused*: it is counted, and added on fresh copies of its
// corners instead, which map back to the original vertices. So a refused face still gives its corners their
// neighbours, and no vertex loses an edge because a face touching it is not manifold. A face with fewer than three
// distinct corners is *degenerate*: its edges count, it has no area.
//
// The answers are in the input's vertex numbering and match what the face lists say directly: v's one-ring is every
// vertex that shares a polygon edge with v. Geometry (triangles, areas, normals) is in mesh_geometry.h, on flat
// arrays, because it runs every frame on deformed positions.

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "core/mesh/mesh_defects.h"

namespace blendmap::core {

class PolygonMesh {
 public:
  /// `vertices` #V by 3 (rig units; vertices no face uses are kept, with no neighbours); faces as above. Throws
  /// Error when a face refers to a vertex outside [0, #V) or the offsets are not ascending from 0.
  PolygonMesh(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
              const std::vector<int>& faceIndices);
  ~PolygonMesh();
  PolygonMesh(PolygonMesh&&) noexcept;
  PolygonMesh& operator=(PolygonMesh&&) noexcept;

  int numVertices() const;
  int numFaces() const;
  /// Faces OpenMesh refused as they are (ascending input face indices); each is held on copies of its corners.
  const std::vector<int>& refusedFaces() const;
  /// Faces with fewer than three distinct corners (ascending): their edges count, nothing else.
  const std::vector<int>& degenerateFaces() const;
  MeshDefects defects() const;

  /// Vertices sharing a polygon edge with v, ascending, without repeats (empty for an unused vertex).
  std::vector<int> oneRing(int v) const;
  /// Undirected polygon edges (u < v), ascending, each once; no triangulation diagonals.
  std::vector<std::pair<int, int>> edges() const;
  /// Edges with a face on one side only: exactly one polygon side runs along them (u < v, ascending). An edge of
  /// three or more faces is not a boundary, nor is an edge a face runs along twice.
  std::vector<std::pair<int, int>> boundaryEdges() const;
  /// Per vertex (#V): 1 when it lies on a boundary edge.
  std::vector<char> boundaryVertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blendmap::core
