#pragma once
// Reading and writing Wavefront OBJ meshes (positions and polygon faces only).
//
// Reading goes through tinyobjloader; on top of it we check what tinyobjloader forgives, so a truncated or damaged
// file is an error naming the file and line rather than a mesh with silently missing parts, and a vertex coordinate
// that is not finite or outside the coordinate bound (util/limits.h) is refused naming its line.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmap::core {

struct ObjMesh {
  Eigen::MatrixXd vertices;         ///< #V by 3
  std::vector<int> faceOffsets{0};  ///< #F+1 offsets into faceIndices
  std::vector<int> faceIndices;     ///< 0-based vertex indices of all polygons, concatenated
};

/// Reads positions and faces. Throws Error naming the file (and line where known).
ObjMesh readObj(const std::string& path);

/// Writes an OBJ with the given positions and faces, atomically.
void writeObj(const std::string& path, const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
              const std::vector<int>& faceIndices, const std::string& comment = "");

}  // namespace blendmap::core
