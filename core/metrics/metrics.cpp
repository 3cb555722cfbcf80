#include "core/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace blendmap::core {

void labelMetrics(const std::vector<std::vector<int>>& labels, const FeatureGraph& graph, const LabelSet& labelSet,
                  TakeMetrics& out) {
  std::vector<char> used(labelSet.numPoses());
  labelingMetrics(
      labels, graph,
      [&](const std::vector<int>& t) {
        std::fill(used.begin(), used.end(), 0);
        int distinct = 0;
        for (int l : t) {
          for (int p : {labelSet.poseA(l), labelSet.poseB(l)})
            if (!used[p]) used[p] = 1, ++distinct;
        }
        return distinct;
      },
      out);
}

MetricsAccumulator::MetricsAccumulator(const Eigen::MatrixXd& neutral, std::vector<int> moving)
    : neutral_(neutral), moving_(std::move(moving)) {}

void MetricsAccumulator::addMarkers(const Eigen::MatrixXd& atMarkers, const Eigen::MatrixXd& targets,
                                    const std::vector<bool>& heldOut) {
  double sq = 0;
  long n = 0;
  for (int m = 0; m < targets.rows(); ++m) {
    if (std::isnan(targets(m, 0))) continue;
    const double d2 = (atMarkers.row(m) - targets.row(m)).squaredNorm();
    if (!heldOut.empty() && heldOut[m]) {
      heldoutSq_ += d2;
      ++heldoutN_;
    } else {
      sq += d2;
      ++n;
    }
  }
  markerSq_ += sq;
  markerN_ += n;
  frameMarker_.push_back(n ? std::sqrt(sq / n) : std::nan(""));
}

void MetricsAccumulator::addMarkerFrame(const Eigen::MatrixXd& outputAtMarkers, const Eigen::MatrixXd& targets,
                                        const std::vector<bool>& heldOut) {
  addMarkers(outputAtMarkers, targets, heldOut);
}

void MetricsAccumulator::addFrame(const Eigen::MatrixXd& output, const Eigen::MatrixXd& targets,
                                  const std::vector<int>& markerVertices, const std::vector<bool>& heldOut,
                                  const Eigen::MatrixXd* truth) {
  Eigen::MatrixXd at(markerVertices.size(), 3);
  for (size_t m = 0; m < markerVertices.size(); ++m)
    at.row(static_cast<Eigen::Index>(m)) = output.row(markerVertices[m]);
  addMarkers(at, targets, heldOut);
  if (!truth) return;
  const Eigen::Index k = static_cast<Eigen::Index>(moving_.size());
  Eigen::MatrixXd o(k, 3), t(k, 3);
  double sq = 0, nothing = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const int v = moving_[i];
    o.row(i) = output.row(v);
    t.row(i) = truth->row(v);
    sq += (o.row(i) - t.row(i)).squaredNorm();
    nothing += (neutral_.row(v) - t.row(i)).squaredNorm();
  }
  denseSq_ += sq;
  nothingSq_ += nothing;
  denseN_ += k;
  frameDense_.push_back(k ? std::sqrt(sq / k) : 0.0);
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
  out.frameMarkerRms = frameMarker_;
  if (framesWithTruth_ > 0) {
    out.frameDenseRms = frameDense_;
    out.denseRms = denseN_ ? std::sqrt(denseSq_ / denseN_) : 0.0;
    out.denseRmsDoNothing = denseN_ ? std::sqrt(nothingSq_ / denseN_) : 0.0;
    out.jitterRatio = jitterTruth_ > 0 ? jitterOut_ / jitterTruth_ : TakeMetrics::kNone;
  }
}

}  // namespace blendmap::core
