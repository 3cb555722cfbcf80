#include "app/studio/picking.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace blendmap::studio {

MeshHit pickMesh(const render::Points3f& positions, const std::vector<uint32_t>& triangles, const render::Ray& ray) {
  MeshHit best;
  float bestT = std::numeric_limits<float>::max();
  float bestU = 0, bestV = 0;
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const Eigen::Vector3f a = positions.row(triangles[t]), b = positions.row(triangles[t + 1]),
                          c = positions.row(triangles[t + 2]);
    const Eigen::Vector3f e1 = b - a, e2 = c - a;
    const Eigen::Vector3f p = ray.direction.cross(e2);
    const float det = e1.dot(p);
    if (std::fabs(det) < 1e-12f) continue;
    const float inv = 1.0f / det;
    const Eigen::Vector3f s = ray.origin - a;
    const float u = s.dot(p) * inv;
    if (u < 0.0f || u > 1.0f) continue;
    const Eigen::Vector3f q = s.cross(e1);
    const float v = ray.direction.dot(q) * inv;
    if (v < 0.0f || u + v > 1.0f) continue;
    const float dist = e2.dot(q) * inv;
    if (dist <= 0.0f || dist >= bestT) continue;
    bestT = dist;
    bestU = u;
    bestV = v;
    best.triangle = static_cast<int>(t / 3);
  }
  if (best.triangle < 0) return best;
  best.hit = true;
  best.distance = bestT;
  best.point = ray.origin + bestT * ray.direction;
  const float w[3] = {1.0f - bestU - bestV, bestU, bestV};
  const int k = w[0] >= w[1] && w[0] >= w[2] ? 0 : (w[1] >= w[2] ? 1 : 2);
  best.vertex = static_cast<int>(triangles[best.triangle * 3 + k]);
  return best;
}

int pickMarker(const render::Points3f& markers, const render::OrbitCamera& camera, int width, int height, float x,
               float y, float radiusPixels) {
  int best = -1;
  float bestD = radiusPixels * radiusPixels;
  for (Eigen::Index m = 0; m < markers.rows(); ++m) {
    if (!std::isfinite(markers(m, 0))) continue;
    Eigen::Vector3f s;
    if (!camera.project(markers.row(m).transpose(), width, height, s)) continue;
    const float d = (s.x() - x) * (s.x() - x) + (s.y() - y) * (s.y() - y);
    if (d <= bestD) bestD = d, best = static_cast<int>(m);
  }
  return best;
}

}  // namespace blendmap::studio
