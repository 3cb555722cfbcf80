#pragma once
// Which vertices a viewport shows: inside the view frustum, facing the camera, and not hidden behind other parts of
// the mesh. The legend counts pose-set coverage over these (issue #3: "the sets in view"), so turning the head to
// the side lists the sets of the side that faces the camera, with shares of what is actually on screen.
//
// Occlusion uses a small CPU depth buffer (no GL readback, so it runs in the logic library and in tests): every
// triangle is rasterised at a reduced resolution with perspective-correct depth, then each vertex is compared with
// the nearest surface at its pixel. A few milliseconds for ICT-FaceKit's 52,000 triangles at 256 pixels.

#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "render/mesh_data.h"

namespace blendmap::studio {

struct VisibilityOptions {
  /// Long side of the depth buffer, pixels (the viewport is scaled down to it, never up).
  int maxResolution = 256;
  /// A vertex counts as visible when it is at most this many depth-buffer pixels (their size in rig units at the
  /// vertex's depth) behind the nearest surface at its pixel; absorbs the slope of the surface within a pixel.
  float depthTolerancePixels = 3.0f;
  /// Also require the vertex normal to face the camera (needs normals; off: frustum and occlusion only).
  bool frontFacing = true;
};

/// Per vertex of `positions` (#V by 3): 1 when visible in a width by height viewport through `camera`. `normals`
/// (#V by 3, may be empty) give the facing test. Only vertices with `mask[v]` set are tested when `mask` is given
/// (the others are 0); all triangles occlude either way.
std::vector<char> visibleVertices(const render::Points3f& positions, const render::Points3f& normals,
                                  const std::vector<uint32_t>& triangles, const render::OrbitCamera& camera, int width,
                                  int height, const std::vector<char>* mask = nullptr,
                                  const VisibilityOptions& options = {});

}  // namespace blendmap::studio
