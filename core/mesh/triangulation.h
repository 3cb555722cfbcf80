#pragma once
// Triangles of a polygon mesh, for drawing, picking and areas.
//
// A convex polygon (every corner turns the same way about the polygon's Newell normal; all of ICT-FaceKit's
// quads) is fanned from its first corner, so its triangles are the ones a renderer always drew. A polygon with a
// reflex corner is ear-clipped in its best-fit plane instead, so its triangles cover exactly its area (a fan from
// a reflex corner folds over itself). Faces with fewer than three corners give no triangle.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace blendmap::core {

struct Triangulation {
  std::vector<uint32_t> indices;  ///< 3 vertex indices per triangle, wound like the polygon
  std::vector<int> face;          ///< per triangle: the polygon it belongs to

  int numTriangles() const { return static_cast<int>(face.size()); }
};

/// Triangulates the polygons (rig layout: face f uses faceIndices[faceOffsets[f] .. faceOffsets[f+1])) with the
/// vertex positions `vertices` (#V by 3) deciding convexity and ears.
Triangulation triangulatePolygons(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
                                  const std::vector<int>& faceIndices);

}  // namespace blendmap::core
