#include "app/eval/face_render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/mesh/triangulation.h"

namespace blendmap::app {

Image renderFace(const core::Rig& rig, const Eigen::MatrixXd& X, const std::vector<Rgb>& colors,
                 const std::vector<MarkerDot>& dots, const FaceView& view, const Eigen::MatrixXd& framing) {
  const int W = view.width, H = view.height;
  Image img(W, H, view.background);
  const int last = view.lastVertex < 0 ? rig.numVertices() - 1 : view.lastVertex;
  const double yaw = view.yawDegrees * M_PI / 180.0, cy = std::cos(yaw), sy = std::sin(yaw);
  auto rot = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(cy * p.x() + sy * p.z(), p.y(), -sy * p.x() + cy * p.z());
  };
  // Frame on the drawn vertices of `framing`.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int v = view.firstVertex; v <= last; ++v) {
    const Eigen::Vector3d p = rot(framing.row(v).transpose());
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  const double margin = 0.04;
  const double scale = std::min(W * (1 - 2 * margin) / (hi.x() - lo.x()), H * (1 - 2 * margin) / (hi.y() - lo.y()));
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  auto project = [&](const Eigen::Vector3d& p3) {
    const Eigen::Vector3d p = rot(p3);
    return Eigen::Vector3d(0.5 * W + (p.x() - centre.x()) * scale, 0.5 * H - (p.y() - centre.y()) * scale, p.z());
  };
  std::vector<Eigen::Vector3d> sp(rig.numVertices());
  for (int v = view.firstVertex; v <= last; ++v) sp[v] = project(X.row(v).transpose());
  std::vector<double> zbuf(static_cast<size_t>(W) * H, -std::numeric_limits<double>::infinity());
  const Eigen::Vector3d light = Eigen::Vector3d(-0.3, 0.4, 1.0).normalized();
  const Rgb skin{225, 200, 180};
  const core::Triangulation tris = core::triangulatePolygons(rig.neutral, rig.faceOffsets, rig.faceIndices);
  std::vector<char> drawn(rig.numFaces(), 1);
  for (int f = 0; f < rig.numFaces(); ++f)
    for (int k = rig.faceOffsets[f]; k < rig.faceOffsets[f + 1]; ++k)
      if (rig.faceIndices[k] < view.firstVertex || rig.faceIndices[k] > last) drawn[f] = 0;
  for (int t = 0; t < tris.numTriangles(); ++t) {
    if (!drawn[tris.face[t]]) continue;
    const int i0 = tris.indices[3 * t], i1 = tris.indices[3 * t + 1], i2 = tris.indices[3 * t + 2];
    const Eigen::Vector3d n3 = rot((X.row(i1) - X.row(i0)).transpose()).cross(rot((X.row(i2) - X.row(i0)).transpose()));
    if (n3.norm() == 0) continue;
    const double shade = 0.25 + 0.75 * std::fabs(n3.normalized().dot(light));
    const Eigen::Vector3d &p0 = sp[i0], &p1 = sp[i1], &p2 = sp[i2];
    const double area = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
    if (std::fabs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
    const Rgb c0 = colors.empty() ? skin : colors[i0], c1 = colors.empty() ? skin : colors[i1],
              c2 = colors.empty() ? skin : colors[i2];
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((p1.x() - px) * (p2.y() - py) - (p2.x() - px) * (p1.y() - py)) / area;
        const double w1 = ((p2.x() - px) * (p0.y() - py) - (p0.x() - px) * (p2.y() - py)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * p0.z() + w1 * p1.z() + w2 * p2.z();
        double& zb = zbuf[static_cast<size_t>(y) * W + x];
        if (z <= zb) continue;
        zb = z;
        auto ch = [&](double u, double v, double w) {
          return static_cast<uint8_t>(std::clamp(shade * (w0 * u + w1 * v + w2 * w), 0.0, 255.0));
        };
        img.set(x, y, {ch(c0.r, c1.r, c2.r), ch(c0.g, c1.g, c2.g), ch(c0.b, c1.b, c2.b)});
      }
  }
  for (const auto& d : dots) {
    const Eigen::Vector3d p = project(d.position);
    if (d.ring) {
      for (int s = 0; s < 24; ++s) {
        const double t0 = 2 * M_PI * s / 24, t1 = 2 * M_PI * (s + 1) / 24;
        img.line(p.x() + d.radius * std::cos(t0), p.y() + d.radius * std::sin(t0), p.x() + d.radius * std::cos(t1),
                 p.y() + d.radius * std::sin(t1), d.color, 1.5);
      }
    } else {
      img.fillCircle(p.x(), p.y(), d.radius + 1, {0, 0, 0});
      img.fillCircle(p.x(), p.y(), d.radius, d.color);
    }
    if (!d.label.empty())
      img.text(static_cast<int>(p.x() + d.radius + 2), static_cast<int>(p.y() - 4), d.label, {30, 30, 30});
  }
  return img;
}

}  // namespace blendmap::app
