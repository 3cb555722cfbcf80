#include "render/mesh_data.h"

#include <atomic>

#include "core/mesh/mesh_geometry.h"

namespace blendmap::render {

uint64_t nextLayerId() {
  static std::atomic<uint64_t> next{1};
  return next++;
}

void MeshData::setPositions(const Points3f& p) {
  positions = p;
  normals = core::vertexNormals(positions, triangles);
  dirty |= kDirtyPositions | kDirtyNormals;
}

void MeshData::setColors(const Points3f& c) {
  colors = c;
  dirty |= kDirtyColors;
}

}  // namespace blendmap::render
