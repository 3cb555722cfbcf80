#pragma once
// The metrics of one solved frame (method.md, "Metrics"), computed here only: the take metrics of metrics.h sum
// these frame by frame (MetricsAccumulator, labelMetrics, poseSetMetrics), and the studio shows them per frame on
// its timeline, so a frame's marker RMS or flip count is the same number in report.json and in the studio.
//
//  marker error   distance between each aligned target marker and the output mesh at its vertex; summed squared
//                 over the present markers that are solved for, and apart over the held-out ones
//  dense error    squared distance between output and truth over the moving vertices, and of the neutral against
//                 the truth (the "do-nothing" error)
//  label flips    features whose label (or pose set) differs from the previous frame's
//  poses          distinct poses in any feature's label (or set); pose sets: distinct labels (or sets)

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/model/label_set.h"

namespace blendmap::core {

struct FrameMetrics {
  double markerSq = 0.0;        ///< squared marker errors summed over present markers not held out, rig units^2
  int markerCount = 0;          ///< those markers
  double heldoutSq = 0.0;       ///< the same over present held-out markers
  int heldoutCount = 0;         ///< those markers
  Eigen::VectorXf markerError;  ///< #M: each marker's error, rig units (NaN: missing)
  double denseSq = 0.0;         ///< squared errors against the truth summed over the moving vertices (0: no truth)
  double nothingSq = 0.0;       ///< the same for the neutral
  long denseCount = 0;          ///< moving vertices counted (0: no truth)
  int flips = 0;                ///< features whose label differs from the previous frame's (0 on the first frame)
  int poses = 0;                ///< distinct poses over the features' labels
  int poseSets = 0;             ///< distinct labels over the features
  double markerRms() const { return markerCount ? std::sqrt(markerSq / markerCount) : 0.0; }
  double denseRms() const { return denseCount ? std::sqrt(denseSq / denseCount) : -1.0; }
};

/// Marker errors of an output given at the markers: `outputAtMarkers` and `targets` are #M by 3 (targets NaN where
/// missing), `heldOut[m]` marks markers hidden from the solve (empty: none). Fills the marker fields of `out`.
void measureMarkers(const Eigen::MatrixXd& outputAtMarkers, const Eigen::MatrixXd& targets,
                    const std::vector<bool>& heldOut, FrameMetrics& out);
/// The same for a whole output mesh (#V by 3) with marker m at vertex `markerVertices[m]`.
void measureMarkers(const Eigen::MatrixXd& output, const Eigen::MatrixXd& targets,
                    const std::vector<int>& markerVertices, const std::vector<bool>& heldOut, FrameMetrics& out);
/// Dense errors of `output` against `truth` (both #V by 3) and of `neutral` against it, over `moving`.
void measureDense(const Eigen::MatrixXd& output, const Eigen::MatrixXd& truth, const Eigen::MatrixXd& neutral,
                  const std::vector<int>& moving, FrameMetrics& out);
/// Flips, poses and pose sets of pair labels (`previous` null on a first frame).
void measureLabels(const std::vector<int>& labels, const std::vector<int>* previous, const LabelSet& labelSet,
                   FrameMetrics& out);
/// The same for pose sets given as one bit mask of poses per feature (P <= 64); for pairs it equals measureLabels.
void measureSetLabels(const std::vector<uint64_t>& masks, const std::vector<uint64_t>* previous, FrameMetrics& out);

}  // namespace blendmap::core
