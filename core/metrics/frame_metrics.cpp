#include "core/metrics/frame_metrics.h"

#include <algorithm>
#include <limits>

namespace blendmap::core {

namespace {
// Marker m's output position is at(m); the sums run in marker order.
template <class At>
void measureMarkersWith(const At& at, const Eigen::MatrixXd& targets, const std::vector<bool>& heldOut,
                        FrameMetrics& out) {
  const Eigen::Index nm = targets.rows();
  out.markerSq = out.heldoutSq = 0.0;
  out.markerCount = out.heldoutCount = 0;
  out.markerError.resize(nm);
  for (Eigen::Index m = 0; m < nm; ++m) {
    if (std::isnan(targets(m, 0))) {
      out.markerError[m] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const double d2 = (at(m) - targets.row(m)).squaredNorm();
    out.markerError[m] = static_cast<float>(std::sqrt(d2));
    if (!heldOut.empty() && heldOut[m]) {
      out.heldoutSq += d2;
      ++out.heldoutCount;
    } else {
      out.markerSq += d2;
      ++out.markerCount;
    }
  }
}
}  // namespace

void measureMarkers(const Eigen::MatrixXd& outputAtMarkers, const Eigen::MatrixXd& targets,
                    const std::vector<bool>& heldOut, FrameMetrics& out) {
  measureMarkersWith([&](Eigen::Index m) { return outputAtMarkers.row(m); }, targets, heldOut, out);
}

void measureMarkers(const Eigen::MatrixXd& output, const Eigen::MatrixXd& targets,
                    const std::vector<int>& markerVertices, const std::vector<bool>& heldOut, FrameMetrics& out) {
  measureMarkersWith([&](Eigen::Index m) { return output.row(markerVertices[m]); }, targets, heldOut, out);
}

void measureDense(const Eigen::MatrixXd& output, const Eigen::MatrixXd& truth, const Eigen::MatrixXd& neutral,
                  const std::vector<int>& moving, FrameMetrics& out) {
  double sq = 0.0, nothing = 0.0;
  for (int v : moving) {
    sq += (output.row(v) - truth.row(v)).squaredNorm();
    nothing += (neutral.row(v) - truth.row(v)).squaredNorm();
  }
  out.denseSq = sq;
  out.nothingSq = nothing;
  out.denseCount = static_cast<long>(moving.size());
}

void measureLabels(const std::vector<int>& labels, const std::vector<int>* previous, const LabelSet& labelSet,
                   FrameMetrics& out) {
  out.flips = 0;
  if (previous)
    for (size_t i = 0; i < labels.size() && i < previous->size(); ++i) out.flips += labels[i] != (*previous)[i];
  std::vector<char> used(labelSet.numPoses(), 0);
  for (int l : labels) used[labelSet.poseA(l)] = used[labelSet.poseB(l)] = 1;
  out.poses = static_cast<int>(std::count(used.begin(), used.end(), 1));
  std::vector<int> distinct = labels;
  std::sort(distinct.begin(), distinct.end());
  out.poseSets = static_cast<int>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
}

void measureSetLabels(const std::vector<uint64_t>& masks, const std::vector<uint64_t>* previous, FrameMetrics& out) {
  out.flips = 0;
  if (previous)
    for (size_t i = 0; i < masks.size() && i < previous->size(); ++i) out.flips += masks[i] != (*previous)[i];
  uint64_t all = 0;
  for (uint64_t m : masks) all |= m;
  out.poses = __builtin_popcountll(all);
  std::vector<uint64_t> distinct = masks;
  std::sort(distinct.begin(), distinct.end());
  out.poseSets = static_cast<int>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
}

}  // namespace blendmap::core
