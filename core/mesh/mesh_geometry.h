#pragma once
// Areas and normals of a triangulated mesh (triangulation.h), on flat arrays so they can run every frame on
// deformed positions (the studio recomputes normals whenever the face moves).
//
// `Points` is a plain Eigen matrix type, #V by 3 (Eigen::MatrixXd for the rig, render::Points3f for the GPU);
// `triangles` holds 3 vertex indices per triangle. Area weighting: a vertex normal is the sum of its triangles'
// cross products (each twice the triangle's area along its unit normal), normalised, so a large face counts more
// than a sliver and a polygon's fan adds up to the polygon's own vector area. On a polygon mesh the weighting
// follows the triangulation: a quad gives its whole area to the two corners its diagonal joins and half of it to
// the other two (no difference on a flat quad, a small one across a sharp crease).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace blendmap::core {

/// Area-weighted vertex normals, #V by 3, unit length (zero for a vertex no triangle uses or whose triangles have
/// no area).
template <class Points>
Points vertexNormals(const Points& positions, const std::vector<uint32_t>& triangles) {
  using Scalar = typename Points::Scalar;
  using Vec = Eigen::Matrix<Scalar, 3, 1>;
  Points n = Points::Zero(positions.rows(), 3);
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    const Vec pa = positions.row(a).transpose(), pb = positions.row(b).transpose(), pc = positions.row(c).transpose();
    const Vec fn = (pb - pa).cross(pc - pa);
    n.row(a) += fn.transpose();
    n.row(b) += fn.transpose();
    n.row(c) += fn.transpose();
  }
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const Scalar len = n.row(v).norm();
    if (len > 0) n.row(v) /= len;
  }
  return n;
}

/// Area of each triangle (#T), squared rig units.
template <class Points>
Eigen::VectorXd triangleAreas(const Points& positions, const std::vector<uint32_t>& triangles) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(triangles.size() / 3));
  for (Eigen::Index t = 0; t < out.size(); ++t) {
    const Eigen::Vector3d a = positions.row(triangles[3 * t]).transpose().template cast<double>(),
                          b = positions.row(triangles[3 * t + 1]).transpose().template cast<double>(),
                          c = positions.row(triangles[3 * t + 2]).transpose().template cast<double>();
    out[t] = 0.5 * (b - a).cross(c - a).norm();
  }
  return out;
}

/// Area of each polygon (#F): the sum of its triangles' areas (`face` maps triangle to polygon, as
/// Triangulation::face), so the area of what is drawn. Squared rig units.
template <class Points>
Eigen::VectorXd faceAreas(const Points& positions, const std::vector<uint32_t>& triangles, const std::vector<int>& face,
                          int numFaces) {
  const Eigen::VectorXd tri = triangleAreas(positions, triangles);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(numFaces);
  for (Eigen::Index t = 0; t < tri.size(); ++t) out[face[t]] += tri[t];
  return out;
}

/// Barycentric vertex areas (#V): a third of each triangle's area to each of its corners, so they sum to the
/// mesh's area. Squared rig units.
template <class Points>
Eigen::VectorXd vertexAreas(const Points& positions, const std::vector<uint32_t>& triangles) {
  const Eigen::VectorXd tri = triangleAreas(positions, triangles);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(positions.rows());
  for (Eigen::Index t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k) out[triangles[3 * t + k]] += tri[t] / 3.0;
  return out;
}

}  // namespace blendmap::core
