#pragma once
// The demo head as an implicit surface: a signed distance function (negative inside, centimetres) built from
// ellipsoids and capsules with smooth unions (cranium, jaw, cheeks, nose, brow ridge, eye sockets, lid shells, neck,
// ears), and the rays the mesher casts onto it. The head is shaped to be star-shaped around HeadLayout::rayOrigin, so
// every ray from there leaves the head exactly once and a latitude/longitude grid of ray hits does not fold.
//
// Units and axes follow ICT-FaceKit: centimetres, +Y up, +Z towards the viewer. The function folds x, so the head is
// mirror-symmetric (x -> -x) by construction; features are given for the left side (+x).

#include <Eigen/Core>

namespace blendmap::core::demo {

/// Fixed layout of the face, centimetres. The mesher adjusts eyeCentre.y so that the pupil lies exactly on a grid row;
/// everything else is a constant of the design.
struct HeadLayout {
  Eigen::Vector3d rayOrigin{0.0, 1.0, 0.0};  ///< C: every skin vertex is on a ray from here
  double eyeRadius = 1.25;                   ///< eyeball radius
  double lidGap = 0.18;  ///< lid shell radius minus eyeball radius: room for the lid over the cornea
  Eigen::Vector3d eyeCentre{3.2, 0.8, 6.3};  ///< left eye; y is moved so the pupil lies exactly on the eye slit row
  double upperLidHeight = 0.44;              ///< neutral opening of the upper lid above the slit at its peak
  double lowerLidHeight = 0.40;              ///< ... and of the lower lid below it
  double upperLidFalloff = 1.2;  ///< how far above the slit the lid warp reaches (> 1.5x the largest opening)
  double lowerLidFalloff = 1.1;  ///< how far below the slit the lower lid warp reaches
  Eigen::Vector3d lipSeam{0.0, -6.4, 8.9};    ///< desired middle of the lip line (its row is snapped to the grid)
  double mouthCornerX = 2.45;                 ///< half-width of the mouth (snapped to a column)
  double mouthCornerDrop = 0.3;               ///< how far the rows are bent down at the mouth corners
  Eigen::Vector3d jawHinge{0.0, -1.5, -0.5};  ///< effective jaw rotation axis (parallel to x), near the ears
  double jawOpenDegrees = 15.0;               ///< how far jawOpen turns the jaw at full weight
};

/// Signed distance (approximately: smooth unions bend it) from q to the head surface; negative inside.
double headSdf(const HeadLayout& layout, const Eigen::Vector3d& q);

/// Unit ray direction for azimuth theta (0 looks along +z, positive towards +x) and elevation phi (positive up).
Eigen::Vector3d headRayDirection(double theta, double phi);

/// Distance along `dir` (unit) from layout.rayOrigin to the first exit from the head: marched in 2 mm steps, then
/// bisected 40 times, so the hit is exact to far below a micrometre and a deterministic function of the ray.
double headRayHit(const HeadLayout& layout, const Eigen::Vector3d& dir);

/// Unit outward surface normal at p: the central-difference gradient of headSdf (step 0.1 mm); +z where it vanishes.
Eigen::Vector3d headNormal(const HeadLayout& layout, const Eigen::Vector3d& p);

}  // namespace blendmap::core::demo
