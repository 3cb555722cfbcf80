#pragma once
// The figures `blendmap eval` writes per take: error against label flips and against poses per frame as the swept
// parameter varies (one line per family, the global solve as reference lines), error over time for the featured
// variants, and the pose-set colourings of the featured variants side by side.

#include <map>
#include <string>
#include <vector>

#include "app/eval/eval_runner.h"
#include "app/eval/image.h"

namespace blendmap::app {

/// A rendering of one variant's pose sets on one frame (made while the variant's retargeter is alive).
struct PoseSetPanel {
  std::string variant;
  Image image{1, 1};
};

/// Renders the face at `frame` coloured by the pose set of each vertex's dominant feature (Blender::dominantFeature;
/// colour = palette::poseSetColor of the set, the studio's, so equal sets look equal across solvers). Global solves
/// colour by each feature's two most contributing poses. Only vertices first..last are drawn.
Image renderPoseSets(const core::Retargeter& r, const core::TakeSolution& sol, int frame, int firstVertex,
                     int lastVertex, const std::string& caption);

/// The frame to render for a take: the one whose feature displacements are largest on average.
int expressiveFrame(const core::Retargeter& r);

/// Writes `<outDir>/<take>_error_vs_flips.png`, `_error_vs_poses.png`, `_over_time.png` and `_pose_sets.png`
/// (when panels are given). `featured` names the variants shown over time and side by side. Returns the file names.
std::vector<std::string> writeTakeFigures(const EvalTake& take, const std::vector<EvalRun>& runs,
                                          const std::vector<std::string>& featured,
                                          const std::vector<PoseSetPanel>& panels, const std::string& outDir);

/// The error a take is judged by: dense RMS / do-nothing with truth, else held-out marker RMS.
double takeError(const EvalTake& take, const EvalRun& run);
std::string takeErrorName(const EvalTake& take);

}  // namespace blendmap::app
