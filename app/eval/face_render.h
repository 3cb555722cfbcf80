#pragma once
// A software rendering of a rig mesh for the evaluation pictures: orthographic view from the front (+z towards the
// viewer, +y up), triangles (core/mesh/triangulation.h) z-buffered, Lambert shading with a fixed light over per-vertex
// colours (interpolated), and optional marker dots drawn on top.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/eval/image.h"
#include "core/formats/rig.h"

namespace blendmap::app {

struct FaceView {
  int width = 360, height = 420;
  /// Vertices drawn (faces all of whose vertices are in [first, last]); ICT-FaceKit's face area is 0..9408.
  int firstVertex = 0, lastVertex = -1;
  /// Yaw of the camera about +y, degrees (0 = straight on).
  double yawDegrees = 0.0;
  Rgb background{255, 255, 255};
};

struct MarkerDot {
  Eigen::Vector3d position;  ///< rig space
  Rgb color;
  double radius = 3.0;
  bool ring = false;  ///< draw as a ring (outline) instead of a filled dot
  std::string label;  ///< optional text beside the dot
};

/// Renders `positions` (#V by 3) with `colors` (#V, or empty for a uniform skin tone) and dots, framed on the drawn
/// vertices of `framing` (#V by 3; pass the neutral so several renderings share one camera).
Image renderFace(const core::Rig& rig, const Eigen::MatrixXd& positions, const std::vector<Rgb>& colors,
                 const std::vector<MarkerDot>& dots, const FaceView& view, const Eigen::MatrixXd& framing);

}  // namespace blendmap::app
