#include "app/studio/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace blendmap::studio {

std::vector<char> visibleVertices(const render::Points3f& positions, const render::Points3f& normals,
                                  const std::vector<uint32_t>& triangles, const render::OrbitCamera& camera, int width,
                                  int height, const std::vector<char>* mask, const VisibilityOptions& options) {
  const int nv = static_cast<int>(positions.rows());
  std::vector<char> out(nv, 0);
  if (nv == 0 || width <= 0 || height <= 0) return out;
  const float scale = std::min(1.0f, static_cast<float>(options.maxResolution) / std::max(width, height));
  const int W = std::max(1, static_cast<int>(std::ceil(width * scale)));
  const int H = std::max(1, static_cast<int>(std::ceil(height * scale)));
  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f proj = camera.projection(static_cast<float>(width) / height);
  const float nearZ = camera.nearPlane(), farZ = camera.farPlane();

  // Screen position (depth-buffer pixels) and view depth (distance along the view axis) of every vertex.
  std::vector<float> sx(nv), sy(nv), depth(nv);
  std::vector<char> inside(nv, 0);
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector4f p(positions(v, 0), positions(v, 1), positions(v, 2), 1.0f);
    const Eigen::Vector4f e = view * p;
    const float d = -e.z();
    depth[v] = d;
    if (!(d > 1e-6f)) continue;
    const Eigen::Vector4f c = proj * e;
    const float nx = c.x() / c.w(), ny = c.y() / c.w();
    sx[v] = (nx + 1.0f) * 0.5f * W;
    sy[v] = (1.0f - ny) * 0.5f * H;
    inside[v] = nx >= -1.0f && nx <= 1.0f && ny >= -1.0f && ny <= 1.0f && d >= nearZ && d <= farZ;
  }

  // The depth buffer: nearest view depth per pixel, interpolating 1/depth (perspective-correct) at pixel centres.
  std::vector<float> zbuf(static_cast<size_t>(W) * H, std::numeric_limits<float>::infinity());
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const int a = static_cast<int>(triangles[t]), b = static_cast<int>(triangles[t + 1]),
              c = static_cast<int>(triangles[t + 2]);
    if (!(depth[a] > 1e-6f && depth[b] > 1e-6f && depth[c] > 1e-6f)) continue;
    const float x0 = sx[a], y0 = sy[a], x1 = sx[b], y1 = sy[b], x2 = sx[c], y2 = sy[c];
    const float area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (std::fabs(area) < 1e-12f) continue;
    const int minX = std::max(0, static_cast<int>(std::floor(std::min({x0, x1, x2}))));
    const int maxX = std::min(W - 1, static_cast<int>(std::ceil(std::max({x0, x1, x2}))));
    const int minY = std::max(0, static_cast<int>(std::floor(std::min({y0, y1, y2}))));
    const int maxY = std::min(H - 1, static_cast<int>(std::ceil(std::max({y0, y1, y2}))));
    if (minX > maxX || minY > maxY) continue;
    const float iza = 1.0f / depth[a], izb = 1.0f / depth[b], izc = 1.0f / depth[c];
    const float inv = 1.0f / area;
    for (int y = minY; y <= maxY; ++y) {
      const float py = y + 0.5f;
      for (int x = minX; x <= maxX; ++x) {
        const float px = x + 0.5f;
        // Barycentrics by edge functions (either winding).
        const float w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) * inv;
        const float w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) * inv;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
        const float z = 1.0f / (w0 * iza + w1 * izb + w2 * izc);
        float& cell = zbuf[static_cast<size_t>(y) * W + x];
        if (z < cell) cell = z;
      }
    }
  }

  // Rig units covered by one depth-buffer pixel at unit depth.
  const float pixelAtUnitDepth = 2.0f * std::tan(camera.fovY * 0.5f) / H;
  const Eigen::Vector3f eye = camera.eye();
  const bool facing = options.frontFacing && normals.rows() == nv;
  // Meshes wound inside-out have normals pointing inwards: flip the test when most normals point at the centroid.
  float orientation = 1.0f;
  if (facing) {
    const Eigen::Vector3f centroid = positions.colwise().mean().transpose();
    double outward = 0.0;
    for (int v = 0; v < nv; ++v) {
      const float d = normals.row(v).dot(positions.row(v) - centroid.transpose());
      outward += d > 1e-6f ? 1.0 : (d < -1e-6f ? -1.0 : 0.0);
    }
    if (outward < 0.0) orientation = -1.0f;
  }
  for (int v = 0; v < nv; ++v) {
    if (mask && !(*mask)[v]) continue;
    if (!inside[v]) continue;
    if (facing) {
      const Eigen::Vector3f n = normals.row(v).transpose();
      const Eigen::Vector3f toEye = eye - positions.row(v).transpose();
      if (n.squaredNorm() > 0.0f && orientation * n.dot(toEye) <= 0.0f) continue;
    }
    const int x = std::clamp(static_cast<int>(sx[v]), 0, W - 1), y = std::clamp(static_cast<int>(sy[v]), 0, H - 1);
    const float nearest = zbuf[static_cast<size_t>(y) * W + x];
    const float tolerance = options.depthTolerancePixels * pixelAtUnitDepth * depth[v] + 1e-4f * depth[v];
    // A vertex whose own triangles all missed pixel centres (tiny ones) leaves its pixel to others; it is visible
    // unless something there is clearly in front of it.
    if (depth[v] <= nearest + tolerance) out[v] = 1;
  }
  return out;
}

}  // namespace blendmap::studio
