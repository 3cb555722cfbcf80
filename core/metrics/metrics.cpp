#include "core/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace blendmap::core {

void labelMetrics(const std::vector<std::vector<int>>& labels, const FeatureGraph& graph, const LabelSet& labelSet,
                  TakeMetrics& out) {
  labelingMetrics(
      labels, graph,
      [&](const std::vector<int>& t, const std::vector<int>* previous, FrameMetrics& frame) {
        measureLabels(t, previous, labelSet, frame);
      },
      out);
}

MetricsAccumulator::MetricsAccumulator(const Eigen::MatrixXd& neutral, std::vector<int> moving)
    : neutral_(neutral), moving_(std::move(moving)) {}

void MetricsAccumulator::add(const FrameMetrics& frame) {
  markerSq_ += frame.markerSq;
  markerN_ += frame.markerCount;
  heldoutSq_ += frame.heldoutSq;
  heldoutN_ += frame.heldoutCount;
  frameMarker_.push_back(frame.markerCount ? std::sqrt(frame.markerSq / frame.markerCount) : std::nan(""));
}

void MetricsAccumulator::addMarkerFrame(const Eigen::MatrixXd& outputAtMarkers, const Eigen::MatrixXd& targets,
                                        const std::vector<bool>& heldOut) {
  FrameMetrics frame;
  measureMarkers(outputAtMarkers, targets, heldOut, frame);
  add(frame);
}

void MetricsAccumulator::addFrame(const Eigen::MatrixXd& output, const Eigen::MatrixXd& targets,
                                  const std::vector<int>& markerVertices, const std::vector<bool>& heldOut,
                                  const Eigen::MatrixXd* truth, FrameMetrics* frameOut) {
  FrameMetrics frame;
  measureMarkers(output, targets, markerVertices, heldOut, frame);
  if (!heldOut.empty()) {
    // The neutral measured by the same code as the output, so the two RMS compare like for like.
    FrameMetrics nothing;
    measureMarkers(neutral_, targets, markerVertices, heldOut, nothing);
    heldoutNothingSq_ += nothing.heldoutSq;
    heldoutNothingN_ += nothing.heldoutCount;
  }
  if (truth) {
    measureDense(output, *truth, neutral_, moving_, frame);
    addDense(output, *truth, frame);
  }
  add(frame);
  if (frameOut) *frameOut = std::move(frame);
}

void MetricsAccumulator::addDense(const Eigen::MatrixXd& output, const Eigen::MatrixXd& truth,
                                  const FrameMetrics& frame) {
  denseSq_ += frame.denseSq;
  nothingSq_ += frame.nothingSq;
  denseN_ += frame.denseCount;
  frameDense_.push_back(frame.denseCount ? std::sqrt(frame.denseSq / frame.denseCount) : 0.0);
  // The jitter's second differences need the last two frames at the moving vertices.
  const Eigen::Index k = static_cast<Eigen::Index>(moving_.size());
  Eigen::MatrixXd o(k, 3), t(k, 3);
  for (Eigen::Index i = 0; i < k; ++i) {
    o.row(i) = output.row(moving_[i]);
    t.row(i) = truth.row(moving_[i]);
  }
  if (framesWithTruth_ >= 2) {
    jitterOut_ += (o - 2.0 * out1_ + out2_).rowwise().norm().sum();
    jitterTruth_ += (t - 2.0 * truth1_ + truth2_).rowwise().norm().sum();
  }
  out2_ = std::move(out1_);
  out1_ = std::move(o);
  truth2_ = std::move(truth1_);
  truth1_ = std::move(t);
  ++framesWithTruth_;
}

void MetricsAccumulator::finish(TakeMetrics& out) const {
  out.markerRms = markerN_ ? std::sqrt(markerSq_ / markerN_) : TakeMetrics::kNone;
  out.heldoutMarkerRms = heldoutN_ ? std::sqrt(heldoutSq_ / heldoutN_) : TakeMetrics::kNone;
  out.heldoutMarkerRmsDoNothing =
      heldoutNothingN_ ? std::sqrt(heldoutNothingSq_ / heldoutNothingN_) : TakeMetrics::kNone;
  out.frameMarkerRms = frameMarker_;
  if (framesWithTruth_ > 0) {
    out.frameDenseRms = frameDense_;
    out.denseRms = denseN_ ? std::sqrt(denseSq_ / denseN_) : 0.0;
    out.denseRmsDoNothing = denseN_ ? std::sqrt(nothingSq_ / denseN_) : 0.0;
    out.jitterRatio = jitterTruth_ > 0 ? jitterOut_ / jitterTruth_ : TakeMetrics::kNone;
  }
}

}  // namespace blendmap::core
