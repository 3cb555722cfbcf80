#pragma once
// glTF 2.0 binary (.glb) of a rig and its weight curves: what Blender imports as a mesh with shape keys and an
// action, Unreal as a skeletal mesh with morph targets, Maya and Houdini through their glTF importers.
//
// Layout: a root node (scene root, no transform) with one child node holding the mesh. The mesh has one triangle
// primitive: the rig neutral's POSITION (metres), NORMAL (area-weighted, core/mesh/mesh_geometry.h) and indices
// (polygons triangulated by core/mesh/triangulation.h), and one morph target per pose with its POSITION deltas
// (metres); the pose names are in the mesh's `extras.targetNames` (the convention Blender and three.js read). One
// animation drives the child node's `weights` with LINEAR keys: frame f of the curves at times[f] seconds.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/export/split_shapes.h"
#include "core/formats/rig.h"

namespace blendmap::core {

struct GltfExportOptions {
  /// Metres per rig unit: every position and delta is multiplied by it (glTF's unit is the metre).
  double metresPerUnit = 1.0;
  /// Name of the mesh, its node and the animation.
  std::string name = "blendmap";
};

/// The .glb bytes. `curves` is frames by P (P = rig.numPoses(), weights as keyed, unitless); `times` has one entry
/// per frame, in seconds, strictly increasing. Throws Error on mismatched sizes, non-increasing times or a rig
/// without faces.
std::string gltfBinary(const Rig& rig, const Eigen::MatrixXd& curves, const std::vector<double>& times,
                       const GltfExportOptions& options = {});

/// The .glb of the rig's neutral with split shapes (split_shapes.h) as its morph targets instead of the poses:
/// sparse POSITION accessors (only the vertices a shape moves are stored), names `pose@marker` or `pose@regionN`,
/// keyed by `split.curves` (frames by shapes). asset.extras.blendmap states the split and its residual (rig units).
std::string gltfBinary(const Rig& rig, const SplitShapes& split, const std::vector<double>& times,
                       const GltfExportOptions& options = {});

}  // namespace blendmap::core
