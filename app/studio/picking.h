#pragma once
// Picking for the inspector: which vertex or marker is under the mouse. Brute force on the CPU (ICT-FaceKit's
// 52,000 triangles take about a millisecond), so it needs no GL and is tested directly.

#include <Eigen/Core>
#include <vector>

#include "render/camera.h"
#include "render/mesh_data.h"

namespace blendmap::studio {

struct MeshHit {
  bool hit = false;
  int triangle = -1;
  int vertex = -1;        ///< the hit triangle's corner nearest the hit point
  float distance = 0.0f;  ///< along the ray, rig units
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
};

/// Nearest intersection of `ray` with the triangles (Moller-Trumbore, both sides).
MeshHit pickMesh(const render::Points3f& positions, const std::vector<uint32_t>& triangles, const render::Ray& ray);

/// The marker whose projection lies within `radiusPixels` of (x, y) in a width by height viewport, nearest first;
/// rows with NaN are skipped. -1 when none.
int pickMarker(const render::Points3f& markers, const render::OrbitCamera& camera, int width, int height, float x,
               float y, float radiusPixels);

}  // namespace blendmap::studio
