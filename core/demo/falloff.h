#pragma once
// Smooth steps and compact kernels shared by the demo head's mesher, its poses and the demo performance. Every pose is
// built from these so that it is exactly zero outside its region (no long tails that would leak into other poses) and
// has zero slope at its edge (no crease in the surface where a pose ends).

#include <algorithm>
#include <cmath>

namespace blendmap::core::demo {

constexpr double kPi = 3.14159265358979323846;

inline double clamp01(double x) {
  return std::min(1.0, std::max(0.0, x));
}

/// 0 below e0, 1 above e1, a cubic with zero slope at both ends in between (e0 > e1 gives the falling step).
inline double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

/// Compact smooth kernel (Wendland-like (1 - d^2)^3): 1 at d = 0, 0 with zero slope and curvature at |d| >= 1.
inline double kernel(double d) {
  if (std::abs(d) >= 1.0) return 0.0;
  const double s = 1.0 - d * d;
  return s * s * s;
}

}  // namespace blendmap::core::demo
