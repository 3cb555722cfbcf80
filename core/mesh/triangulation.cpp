#include "core/mesh/triangulation.h"

#include <Eigen/Geometry>
#include <cmath>

namespace blendmap::core {

namespace {

// Twice the signed area of the 2D triangle (a, b, c): positive when it turns counter-clockwise.
double turn(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
}

bool insideTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const Eigen::Vector2d& c) {
  return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
}

void emit(Triangulation& t, int f, int a, int b, int c) {
  t.indices.push_back(static_cast<uint32_t>(a));
  t.indices.push_back(static_cast<uint32_t>(b));
  t.indices.push_back(static_cast<uint32_t>(c));
  t.face.push_back(f);
}

// Ear clipping of one polygon given in its plane, counter-clockwise. Falls back to a fan of what is left when no
// ear exists (a self-intersecting polygon), so every polygon still gives n - 2 triangles.
void earClip(Triangulation& t, int f, const int* corner, std::vector<Eigen::Vector2d> p) {
  std::vector<int> left(p.size());
  for (size_t k = 0; k < p.size(); ++k) left[k] = static_cast<int>(k);
  while (left.size() > 3) {
    const size_t n = left.size();
    bool clipped = false;
    for (size_t k = 0; k < n && !clipped; ++k) {
      const int a = left[(k + n - 1) % n], b = left[k], c = left[(k + 1) % n];
      if (turn(p[a], p[b], p[c]) <= 0) continue;  // reflex or flat: not an ear
      bool empty = true;
      for (int q : left)
        if (q != a && q != b && q != c && insideTriangle(p[q], p[a], p[b], p[c])) {
          empty = false;
          break;
        }
      if (!empty) continue;
      emit(t, f, corner[a], corner[b], corner[c]);
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (size_t k = 1; k + 1 < left.size(); ++k) emit(t, f, corner[left[0]], corner[left[k]], corner[left[k + 1]]);
}

}  // namespace

Triangulation triangulatePolygons(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
                                  const std::vector<int>& faceIndices) {
  Triangulation t;
  std::vector<Eigen::Vector2d> plane;
  for (size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
    const int b = faceOffsets[f], e = faceOffsets[f + 1], n = e - b;
    const int* corner = faceIndices.data() + b;
    if (n < 3) continue;
    auto at = [&](int k) -> Eigen::Vector3d { return vertices.row(corner[(k + n) % n]).transpose(); };
    bool convex = true;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell: twice the vector area
    if (n > 3) {
      for (int k = 0; k < n; ++k) normal += at(k).cross(at(k + 1));
      for (int k = 0; k < n && convex; ++k) convex = (at(k) - at(k - 1)).cross(at(k + 1) - at(k)).dot(normal) >= 0;
    }
    if (convex || normal.squaredNorm() == 0) {
      for (int k = 1; k + 1 < n; ++k) emit(t, static_cast<int>(f), corner[0], corner[k], corner[k + 1]);
      continue;
    }
    // The polygon's plane, axes chosen so the polygon runs counter-clockwise in it.
    const Eigen::Vector3d z = normal.normalized();
    const Eigen::Vector3d x = z.unitOrthogonal(), y = z.cross(x);
    plane.resize(n);
    for (int k = 0; k < n; ++k) plane[k] = Eigen::Vector2d(at(k).dot(x), at(k).dot(y));
    earClip(t, static_cast<int>(f), corner, plane);
  }
  return t;
}

}  // namespace blendmap::core
