#pragma once
// Turning a solved take into what users and reports consume: blended meshes (streamed), weight curves and metrics.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/metrics/metrics.h"
#include "core/retarget/retargeter.h"

namespace blendmap::core {

struct Evaluation {
  TakeMetrics metrics;
  Eigen::MatrixXd curves;  ///< frames by P: each pose's weight averaged over the moving vertices
  double blendMs = 0.0;    ///< time spent blending meshes, milliseconds
};

/// Blends every solved frame, accumulates the metrics and curves, and hands each blended mesh to `onMesh` (may be
/// empty; the PC2 writer streams from here). `truth` (one #V by 3 mesh per frame) may be null.
Evaluation evaluate(const Retargeter& retargeter, const TakeSolution& solution,
                    const std::vector<Eigen::MatrixXd>* truth,
                    const std::function<void(int frame, const Eigen::MatrixXd& mesh)>& onMesh = {});

/// Checks that a truth cache fits the rig and take; throws Error naming `source` otherwise.
void checkTruth(const std::vector<Eigen::MatrixXd>& truth, int numVertices, int numFrames, const std::string& source);

}  // namespace blendmap::core
