#include "render/mesh_data.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>

namespace blendmap::render {

uint64_t nextLayerId() {
  static std::atomic<uint64_t> next{1};
  return next++;
}

void MeshData::setPositions(const Points3f& p) {
  positions = p;
  normals = vertexNormals(positions, triangles);
  dirty |= kDirtyPositions | kDirtyNormals;
}

void MeshData::setColors(const Points3f& c) {
  colors = c;
  dirty |= kDirtyColors;
}

std::vector<uint32_t> triangulatePolygons(const std::vector<int>& faceOffsets, const std::vector<int>& faceIndices) {
  std::vector<uint32_t> tris;
  for (size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
    const int b = faceOffsets[f], e = faceOffsets[f + 1];
    for (int k = b + 1; k + 1 < e; ++k) {
      tris.push_back(static_cast<uint32_t>(faceIndices[b]));
      tris.push_back(static_cast<uint32_t>(faceIndices[k]));
      tris.push_back(static_cast<uint32_t>(faceIndices[k + 1]));
    }
  }
  return tris;
}

std::vector<uint32_t> polygonEdges(const std::vector<int>& faceOffsets, const std::vector<int>& faceIndices) {
  std::vector<uint64_t> keys;
  for (size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
    const int b = faceOffsets[f], e = faceOffsets[f + 1];
    for (int k = b; k < e; ++k) {
      uint32_t u = static_cast<uint32_t>(faceIndices[k]);
      uint32_t v = static_cast<uint32_t>(faceIndices[k + 1 < e ? k + 1 : b]);
      if (u == v) continue;
      if (u > v) std::swap(u, v);
      keys.push_back((static_cast<uint64_t>(u) << 32) | v);
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<uint32_t> edges;
  edges.reserve(keys.size() * 2);
  for (uint64_t k : keys) {
    edges.push_back(static_cast<uint32_t>(k >> 32));
    edges.push_back(static_cast<uint32_t>(k & 0xffffffffu));
  }
  return edges;
}

Points3f vertexNormals(const Points3f& positions, const std::vector<uint32_t>& triangles) {
  Points3f n = Points3f::Zero(positions.rows(), 3);
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    const Eigen::Vector3f pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    const Eigen::Vector3f fn = (pb - pa).cross(pc - pa);  // length = twice the area: area weighting
    n.row(a) += fn.transpose();
    n.row(b) += fn.transpose();
    n.row(c) += fn.transpose();
  }
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const float len = n.row(v).norm();
    if (len > 0) n.row(v) /= len;
  }
  return n;
}

}  // namespace blendmap::render
