#pragma once
// The files `blendmap retarget` writes (and the studio exports), each as text built in memory so they can be staged
// and moved into place together:
//   labels.csv   frame,marker,vertex,pose_a,pose_b,w0,wa,wb   (pose names; one row per feature per frame)
//   curves.csv   frame,<pose name>,...                        (rig curves: the weights in [0, 1] whose plain
//                                                             blendshape sum best fits mesh.pc2; Evaluation::curves)
//   report.json  parameters, metrics, timings, graph, per-frame energies
//   mesh.pc2     the blended mesh of every frame (written by the pipeline, streamed)

#include <string>

#include "core/pipeline/evaluation.h"
#include "core/retarget/retargeter.h"
#include "core/util/json.h"

namespace blendmap::core {

struct ReportTimings {
  double loadMs = 0, setupMs = 0, unaryMs = 0, solveMs = 0, blendMs = 0, totalMs = 0;
};

std::string labelsCsvText(const Retargeter& r, const TakeSolution& solution);
std::string curvesCsvText(const Retargeter& r, const Eigen::MatrixXd& curves);
/// Weight curves in a frames-by-poses matrix with frame numbers (used for truth curves too).
std::string curvesCsvText(const std::vector<std::string>& poseNames, const std::vector<int>& frameNumbers,
                          const Eigen::MatrixXd& curves);
Json reportJson(const Retargeter& r, const TakeSolution& solution, const Evaluation& ev, const ReportTimings& t);
/// The one-screen summary printed by the CLI.
std::string summaryText(const Retargeter& r, const TakeSolution& solution, const Evaluation& ev,
                        const ReportTimings& t);

}  // namespace blendmap::core
