#pragma once
// CPU-side geometry the renderer draws, with dirty flags that drive lazy GPU uploads (in the manner of libigl's
// MeshGL): whoever changes a field sets its bit, the renderer uploads only flagged fields on the next draw and clears
// the bits. Every layer carries a process-unique `id` so a renderer can keep its GPU buffers per layer.
//
// Shapes: positions, normals and colours are #V by 3 row-major floats (rig units; unit normals; linear RGB in
// [0, 1]); `triangles` holds 3 vertex indices per triangle, `edges` 2 per wireframe segment (the polygons' own
// edges, so quads show as quads). Triangles, edges and normals come from the mesh module (core/mesh:
// triangulation.h, PolygonMesh::edges, mesh_geometry.h), as for every other user of the rig's mesh.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace blendmap::render {

using Points3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

enum DirtyBits : uint32_t {
  kDirtyPositions = 1u << 0,
  kDirtyNormals = 1u << 1,
  kDirtyColors = 1u << 2,
  kDirtyTriangles = 1u << 3,
  kDirtyEdges = 1u << 4,
  kDirtyAll = 0x1fu,
};

/// A fresh id for a new layer.
uint64_t nextLayerId();

/// A triangle mesh with per-vertex normals and colours.
struct MeshData {
  Points3f positions;
  Points3f normals;
  Points3f colors;
  std::vector<uint32_t> triangles;
  std::vector<uint32_t> edges;
  uint32_t dirty = kDirtyAll;
  uint64_t id = nextLayerId();

  int numVertices() const { return static_cast<int>(positions.rows()); }
  /// Replaces the positions and recomputes the area-weighted normals from `triangles` (sets both bits).
  void setPositions(const Points3f& p);
  /// Replaces the colours (sets the colour bit).
  void setColors(const Points3f& c);
};

/// Round points drawn at a fixed size in pixels (markers): a disc of `colors` inside a rim of `outlines`.
struct PointLayer {
  Points3f positions;  ///< #points by 3, rig units; rows with NaN are not drawn
  Points3f colors;     ///< #points by 3
  /// #points by 3 rim colours, part of the colour field (kDirtyColors); empty: a dark shade of each point's colour.
  /// The app picks them against what lies under the point (palette::contrastOutline), so a dot reads on any set.
  Points3f outlines;
  float size = 8.0f;     ///< diameter in pixels
  bool overlay = false;  ///< drawn over everything, in layer order (no depth test): editing highlights
  uint32_t dirty = kDirtyAll;
  uint64_t id = nextLayerId();
};

/// Line segments (error vectors): rows 2k and 2k+1 are the ends of segment k.
struct LineLayer {
  Points3f positions;    ///< 2 #segments by 3, rig units
  Points3f colors;       ///< 2 #segments by 3
  bool overlay = false;  ///< drawn over everything (no depth test)
  uint32_t dirty = kDirtyAll;
  uint64_t id = nextLayerId();
};

}  // namespace blendmap::render
