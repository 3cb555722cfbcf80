#pragma once
// The metrics every report, table and benchmark uses (method.md, "Metrics"), computed one way only, here.
//
//  marker RMS          RMS distance between aligned target markers and the blended mesh at their vertices (features)
//  held-out marker RMS the same at markers hidden from the solve; also the "do-nothing" held-out RMS of the neutral
//                      (the RMS of the held-out markers' target displacements), its natural scale
//  dense RMS           RMS over frames and moving vertices between output and truth (needs truth); also the
//                      "do-nothing" RMS of the neutral against the truth, the natural scale for it
//  label flips         fraction of (feature, frame > first) whose label differs from the previous frame's
//  edge discontinuity  fraction of graph edges whose two labels differ, averaged over frames
//  poses per frame     distinct non-neutral poses in any feature's label, averaged over frames
//  active poses        distinct poses whose weight exceeds kActivePoseWeight (0.01) in some feature (local solvers)
//                      or globally (global solver), averaged over frames: the one pose count all solvers share
//  jitter ratio        sum |x(f+1) - 2x(f) + x(f-1)| over moving vertices and frames, output over truth

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "core/metrics/frame_metrics.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

/// A pose is "active" in a frame when its weight exceeds this somewhere.
constexpr double kActivePoseWeight = 0.01;

struct TakeMetrics {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double markerRms = kNone;
  double heldoutMarkerRms = kNone;
  double heldoutMarkerRmsDoNothing = kNone;  ///< the neutral's held-out marker RMS (needs a whole output mesh)
  double labelFlips = kNone;
  double edgeDiscontinuity = kNone;
  double posesPerFrame = kNone;
  double activePosesPerFrame = kNone;  ///< poses with weight > kActivePoseWeight, averaged over frames
  double denseRms = kNone;
  double denseRmsDoNothing = kNone;
  double jitterRatio = kNone;
  std::vector<double> frameMarkerRms;  ///< per frame
  std::vector<double> frameDenseRms;   ///< per frame (empty without truth)
  std::vector<int> frameFlips;         ///< per frame: features whose label changed from the previous frame
  std::vector<int> framePoses;         ///< per frame: distinct poses used
  std::vector<int> frameActivePoses;   ///< per frame: poses with weight > kActivePoseWeight
  bool hasTruth() const { return !frameDenseRms.empty(); }
};

/// The label metrics of any per-feature labeling (`labels` frames by features, compared with !=): fills labelFlips,
/// edgeDiscontinuity, posesPerFrame, frameFlips and framePoses. `measure(frame, previousOrNull, FrameMetrics&)` is
/// frame_metrics' per-frame count (measureLabels for pose pairs, measureSetLabels for pose-set masks), so a frame's
/// flips and poses are the same numbers in report.json and on the studio's timeline.
template <class Label, class Measure>
void labelingMetrics(const std::vector<std::vector<Label>>& labels, const FeatureGraph& graph, Measure&& measure,
                     TakeMetrics& out) {
  const int nf = static_cast<int>(labels.size());
  out.frameFlips.assign(nf, 0);
  out.framePoses.assign(nf, 0);
  if (nf == 0) return;
  long flips = 0, flipSamples = 0;
  double disc = 0.0, poses = 0.0;
  FrameMetrics frame;
  for (int f = 0; f < nf; ++f) {
    const auto& t = labels[f];
    measure(t, f > 0 ? &labels[f - 1] : nullptr, frame);
    if (f > 0) {
      out.frameFlips[f] = frame.flips;
      flips += frame.flips;
      flipSamples += static_cast<long>(t.size());
    }
    if (!graph.edges.empty()) {
      int differ = 0;
      for (const auto& [i, j] : graph.edges) differ += t[i] != t[j];
      disc += static_cast<double>(differ) / graph.edges.size();
    }
    out.framePoses[f] = frame.poses;
    poses += frame.poses;
  }
  out.labelFlips = flipSamples ? static_cast<double>(flips) / flipSamples : 0.0;
  out.edgeDiscontinuity = graph.edges.empty() ? 0.0 : disc / nf;
  out.posesPerFrame = poses / nf;
}

/// Label-only metrics of a sequence of per-frame labelings (frames by features).
void labelMetrics(const std::vector<std::vector<int>>& labels, const FeatureGraph& graph, const LabelSet& labelSet,
                  TakeMetrics& out);

/// Accumulates the geometric metrics frame by frame, so whole takes never need to be held in memory.
class MetricsAccumulator {
 public:
  /// `moving` = the rig's moving vertices (Rig::movingVertices()); `neutral` is #V by 3.
  MetricsAccumulator(const Eigen::MatrixXd& neutral, std::vector<int> moving);

  /// One frame: `output` the blended mesh (#V by 3); `targets` the aligned target markers (#M by 3, NaN missing) at
  /// `markerVertices`; `heldOut[m]` true for markers hidden from the solve; `truth` the true mesh or nullptr. The
  /// frame's own metrics (frame_metrics.h) go to `frameOut` if given. The neutral is measured the same way, for the
  /// do-nothing held-out RMS.
  void addFrame(const Eigen::MatrixXd& output, const Eigen::MatrixXd& targets, const std::vector<int>& markerVertices,
                const std::vector<bool>& heldOut, const Eigen::MatrixXd* truth, FrameMetrics* frameOut = nullptr);
  /// Same, when only the marker vertices of the output were computed (`outputAtMarkers` is #M by 3); such frames do
  /// not count towards the do-nothing held-out RMS.
  void addMarkerFrame(const Eigen::MatrixXd& outputAtMarkers, const Eigen::MatrixXd& targets,
                      const std::vector<bool>& heldOut);
  /// Fills the geometric fields of `out`.
  void finish(TakeMetrics& out) const;

 private:
  void add(const FrameMetrics& frame);
  void addDense(const Eigen::MatrixXd& output, const Eigen::MatrixXd& truth, const FrameMetrics& frame);
  const Eigen::MatrixXd& neutral_;
  std::vector<int> moving_;
  double markerSq_ = 0, heldoutSq_ = 0, heldoutNothingSq_ = 0;
  long markerN_ = 0, heldoutN_ = 0, heldoutNothingN_ = 0;
  double denseSq_ = 0, nothingSq_ = 0;
  long denseN_ = 0;
  double jitterOut_ = 0, jitterTruth_ = 0;
  std::vector<double> frameMarker_, frameDense_;
  // The last two frames at the moving vertices, for second differences.
  Eigen::MatrixXd out1_, out2_, truth1_, truth2_;
  int framesWithTruth_ = 0;
};

}  // namespace blendmap::core
