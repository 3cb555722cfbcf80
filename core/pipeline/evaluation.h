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
  /// Frames by P: the rig curves, what curves.csv holds. Per frame the weights in [0, 1] whose plain blendshape sum
  /// comes closest (least squares over the moving vertices) to the blended mesh (pipeline/rig_curve_fit.h); for the
  /// global solve the solved weights themselves.
  Eigen::MatrixXd curves;
  /// RMS over frames and moving vertices of |rig curves' blendshape sum - blended mesh|, rig units
  /// (report.json's metrics.curve_fit_rms; 0 to rounding for the global solve).
  double curveFitRms = 0.0;
  /// Frames by P: each pose's weight averaged over the moving vertices (Retargeter::poseCurves; the studio's
  /// per-frame statistics).
  Eigen::MatrixXd meanWeights;
  double blendMs = 0.0;  ///< time spent blending meshes, milliseconds
};

/// Blends every solved frame, accumulates the metrics and curves, and hands each blended mesh to `onMesh` (may be
/// empty; the PC2 writer streams from here). `truth` (one #V by 3 mesh per frame) may be null.
Evaluation evaluate(const Retargeter& retargeter, const TakeSolution& solution,
                    const std::vector<Eigen::MatrixXd>* truth,
                    const std::function<void(int frame, const Eigen::MatrixXd& mesh)>& onMesh = {});

/// Checks that a truth cache fits the rig and take; throws Error naming `source` otherwise.
void checkTruth(const std::vector<Eigen::MatrixXd>& truth, int numVertices, int numFrames, const std::string& source);

}  // namespace blendmap::core
