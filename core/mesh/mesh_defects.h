#pragma once
// What a polygon mesh could not take as it is (PolygonMesh, polygon_mesh.h), reported when a rig loads. Its own
// header because the Rig carries it and every layer includes the Rig.

#include <string>

namespace blendmap::core {

struct MeshDefects {
  int refusedFaces = 0;     ///< non-manifold faces (complex edge or vertex, flipped neighbour, repeated corner)
  int degenerateFaces = 0;  ///< faces with fewer than three distinct corners

  bool empty() const { return refusedFaces == 0 && degenerateFaces == 0; }
  /// "2 non-manifold faces, 1 degenerate face" (empty string when there are none).
  std::string describe() const;
};

}  // namespace blendmap::core
