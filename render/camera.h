#pragma once
// An orbit camera around a target point: what the studio's viewports look through, and what picking inverts.
//
// The camera sits at `distance` from `target`, turned by `yaw` about +y and `pitch` about the camera's x axis;
// yaw = pitch = 0 looks at the face from +z (the front view of ICT-FaceKit and the demo rig, whose faces look down
// +z with +y up). Lengths are in rig units (centimetres for both rigs), angles in radians. Screen coordinates are
// pixels inside the viewport with the origin at its top-left corner, as ImGui reports the mouse. No GL here: the
// matrices are plain Eigen, column-major like OpenGL expects.

#include <Eigen/Core>

namespace blendmap::render {

struct Ray {
  Eigen::Vector3f origin;     ///< rig space
  Eigen::Vector3f direction;  ///< unit length
};

class OrbitCamera {
 public:
  Eigen::Vector3f target = Eigen::Vector3f::Zero();  ///< point orbited around, rig space
  float yaw = 0.0f;                                  ///< radians about +y; positive moves the camera towards +x
  float pitch = 0.0f;      ///< radians; positive looks from above; kept within (-89, 89) degrees
  float distance = 50.0f;  ///< from target to eye, rig units
  float fovY = 0.5236f;    ///< vertical field of view, radians (30 degrees)

  Eigen::Vector3f eye() const;
  /// World to camera (4 by 4).
  Eigen::Matrix4f view() const;
  /// Camera to clip space for a viewport of this aspect ratio (width / height), 4 by 4.
  Eigen::Matrix4f projection(float aspect) const;

  /// Mouse drag by (dx, dy) pixels: turns the camera (0.01 radians per pixel).
  void orbit(float dx, float dy);
  /// Mouse drag by (dx, dy) pixels in a viewport `viewportHeight` pixels tall: moves the target so the point under
  /// the cursor follows it.
  void pan(float dx, float dy, int viewportHeight);
  /// Zoom by `steps` wheel notches (positive: closer), 10% of the distance per notch.
  void zoom(float steps);
  /// Places the target at `center` and backs off so a sphere of `radius` fills the view; keeps the direction.
  void frame(const Eigen::Vector3f& center, float radius);
  /// Looks from the front (+z) or from the character's left side (+x), keeping target and distance.
  void presetFront();
  void presetSide();

  /// The ray through pixel (x, y) of a width by height viewport.
  Ray ray(float x, float y, int width, int height) const;
  /// Projects a rig-space point: (pixel x, pixel y, NDC depth in [-1, 1]). False when behind the camera.
  bool project(const Eigen::Vector3f& p, int width, int height, Eigen::Vector3f& out) const;

  float nearPlane() const;
  float farPlane() const;
  /// Radius of the last frame() call, used to choose clipping planes that hold the whole face.
  float sceneRadius = 20.0f;
};

}  // namespace blendmap::render
