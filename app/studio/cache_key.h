#pragma once
// Keys for the studio's per-frame caches. A viewport's geometry, colours, legend, map overlay and the inspector's
// pick are each rebuilt only when the key of what they were built from changes; the keys combine every input by
// hash mixing (boost's hash_combine), so a change of any one input changes the key.

#include <cstdint>
#include <functional>

#include "render/camera.h"

namespace blendmap::studio {

/// Combines `v` into the running key `h`.
inline uint64_t mix(uint64_t h, uint64_t v) {
  return (h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2)));
}

/// Every field of the camera, so a change of any one (and not some weighted sum of them) invalidates what depends on
/// the view: the inspector's pick, the legend's visible vertices.
inline uint64_t cameraKey(const render::OrbitCamera& c) {
  uint64_t h = 0;
  for (float v : {c.yaw, c.pitch, c.distance, c.fovY, c.target.x(), c.target.y(), c.target.z()})
    h = mix(h, std::hash<float>()(v));
  return h;
}

}  // namespace blendmap::studio
