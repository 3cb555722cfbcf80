#pragma once
// A `blendmap retarget` output folder read back for export: curves.csv (the rig curves), mesh.pc2 (the blended
// meshes), report.json (the take's frame rate, the solver and the blend options) and, for split shapes, labels.csv.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/blend/blender.h"
#include "core/formats/pc2.h"
#include "core/formats/rig.h"
#include "core/util/limits.h"

namespace blendmap::core {

/// Weight curves as curves.csv holds them: `frame,<pose>,...` then one row per frame.
struct CurveTable {
  std::vector<std::string> poseNames;  ///< column names after `frame`
  std::vector<int> frameNumbers;       ///< one per row
  Eigen::MatrixXd values;              ///< frames by poses, unitless weights
};

/// Parses curves.csv text; errors name `source`, the line and what is wrong (a short row, a non-number).
CurveTable parseCurvesCsv(const std::string& text, const std::string& source);

struct RetargetFolder {
  std::string dir;
  CurveTable curves;
  double fps = 0.0;  ///< frames per second (report.json's "fps")
  Pc2Header meshHeader;
  std::string solver;       ///< report.json's "solver"
  BlendOptions blend;       ///< report.json's "blend" (defaults for folders written before it was recorded)
  bool blendKnown = false;  ///< report.json has a "blend" block
  /// The run blended with method.md's partition of unity (no per-pose or off-surface variant): split shapes by
  /// features reproduce it exactly.
  bool partitionBlend = true;
  std::string graphKind;  ///< report.json's "graph"."kind" ("" when absent)
};

/// Reads curves.csv, report.json and mesh.pc2's header from `dir`. Throws Error naming the folder or file when the
/// folder is missing, a file is missing or malformed, or mesh.pc2 and curves.csv disagree on the frame count.
RetargetFolder readRetargetFolder(const std::string& dir);

/// Checks that the rig fits the folder (mesh.pc2's point count is its vertex count) and returns the curves in the
/// rig's pose order (frames by rig poses). Throws Error naming both when a vertex count or a pose name disagrees.
Eigen::MatrixXd curvesForRig(const RetargetFolder& folder, const Rig& rig);

}  // namespace blendmap::core
