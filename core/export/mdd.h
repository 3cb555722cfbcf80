#pragma once
// MDD point caches (Houdini, Blender's MDD importer, LightWave), big-endian:
//   int32 frames, int32 points, float32 times[frames] (seconds), then per frame float32 x, y, z per point.

#include <Eigen/Core>
#include <iosfwd>
#include <vector>

namespace blendmap::core {

/// Writes `frames` (each #points by 3, the caller's units) with frame f at time f / fps seconds. Throws Error when
/// there is no frame, the frames' point counts differ, or fps is not positive.
void writeMdd(std::ostream& out, const std::vector<Eigen::MatrixXd>& frames, double fps);

}  // namespace blendmap::core
