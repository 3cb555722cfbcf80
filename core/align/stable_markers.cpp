#include "core/align/stable_markers.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/format.h"

namespace blendmap::core {

double pointSpread(const Eigen::MatrixXd& P) {
  if (P.rows() < 3) return 0.0;
  Eigen::MatrixXd centred = P.rowwise() - P.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const auto s = svd.singularValues();
  return s[0] > 0 ? s[1] / s[0] : 0.0;
}

namespace {

std::vector<int> sampledFrames(const Take& take, int maxFrames) {
  const int nf = take.numFrames();
  const int stride = std::max(1, (nf + std::max(1, maxFrames) - 1) / std::max(1, maxFrames));
  std::vector<int> out;
  for (int f = 0; f < nf; f += stride) out.push_back(f);
  return out;
}

// Standard deviation of |x_a - x_b| over the frames where both are present (0 with fewer than two such frames).
// Two passes, not sum of squares minus squared mean: distances of tens of units that vary by 1e-6 would cancel.
double pairDeviation(const Take& take, const std::vector<int>& frames, int a, int b) {
  double sum = 0.0;
  int n = 0;
  for (int f : frames)
    if (take.present(f, a) && take.present(f, b))
      sum += (take.positions[f].row(a) - take.positions[f].row(b)).norm(), ++n;
  if (n < 2) return 0.0;
  const double mean = sum / n;
  double var = 0.0;
  for (int f : frames)
    if (take.present(f, a) && take.present(f, b)) {
      const double d = (take.positions[f].row(a) - take.positions[f].row(b)).norm() - mean;
      var += d * d;
    }
  return std::sqrt(var / n);
}

double rigidityOf(const Eigen::MatrixXd& S, const std::vector<int>& local) {
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < local.size(); ++i)
    for (size_t j = i + 1; j < local.size(); ++j) sum += S(local[i], local[j]) * S(local[i], local[j]), ++n;
  return n ? std::sqrt(sum / n) : 0.0;
}

std::string names(const Take& take, const std::vector<int>& markers) {
  std::string out;
  for (size_t i = 0; i < markers.size(); ++i) out += (i ? "," : "") + take.markerNames[markers[i]];
  return out;
}

}  // namespace

double markerSetRigidity(const Take& take, const std::vector<int>& markers, int maxFrames) {
  const std::vector<int> frames = sampledFrames(take, maxFrames);
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < markers.size(); ++i)
    for (size_t j = i + 1; j < markers.size(); ++j) {
      const double s = pairDeviation(take, frames, markers[i], markers[j]);
      sum += s * s, ++n;
    }
  return n ? std::sqrt(sum / n) : 0.0;
}

StableMarkerChoice chooseStableMarkers(const Take& take, const Rig& rig, const std::vector<int>& markerVertices,
                                       const std::vector<bool>& excluded, double scale,
                                       const StableMarkerOptions& options) {
  StableMarkerChoice out;
  std::vector<int> candidates;
  for (int m = 0; m < take.numMarkers(); ++m)
    if (!excluded[m]) candidates.push_back(m);
  const int nc = static_cast<int>(candidates.size());
  int count = std::max(options.minCount, static_cast<int>(std::lround(options.fraction * nc)));
  count = std::clamp(count, std::min(3, nc), nc);

  // Rig-based: least-moving vertices first; grow past `count` while the set is (nearly) collinear.
  {
    const Eigen::VectorXd motion = rig.maxDisplacement();
    std::vector<int> order = candidates;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return motion[markerVertices[a]] < motion[markerVertices[b]]; });
    auto points = [&](int n) {
      Eigen::MatrixXd P(n, 3);
      for (int k = 0; k < n; ++k) P.row(k) = rig.neutral.row(markerVertices[order[k]]);
      return P;
    };
    int n = count;
    while (n < nc && pointSpread(points(n)) < 0.1) ++n;
    out.rigMarkers.assign(order.begin(), order.begin() + n);
    std::sort(out.rigMarkers.begin(), out.rigMarkers.end());
  }
  out.markers = out.rigMarkers;
  out.used = StableChoice::Rig;
  const bool wantTake = options.choice != StableChoice::Rig;
  if (!wantTake || nc < 3) {
    out.reason = "the markers the rig's poses move least " + names(take, out.markers) + " (--stable-choice rig)";
    return out;
  }
  if (nc > options.maxTakeCandidates) {
    out.reason = "the markers the rig's poses move least (" + std::to_string(nc) +
                 " candidates: too many to compare every pair over the take)";
    return out;
  }

  // Take-based: pair-distance deviations over the take, then a greedy rigid cluster.
  const std::vector<int> frames = sampledFrames(take, options.maxFrames);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nc, nc);
  Eigen::MatrixXi both = Eigen::MatrixXi::Zero(nc, nc);
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j) {
      S(i, j) = S(j, i) = scale * pairDeviation(take, frames, candidates[i], candidates[j]);
      int n = 0;
      for (int f : frames) n += take.present(f, candidates[i]) && take.present(f, candidates[j]);
      both(i, j) = both(j, i) = n;
    }
  // Pairs seen together in fewer than half the frames cannot vouch for each other.
  const int minBoth = std::max(2, static_cast<int>(frames.size()) / 2);
  // Each marker's rigidity with the face at large: the median deviation of its distances to the other candidates.
  // Only the half of the candidates that the rig's poses move least may enter: a take rarely moves every part of
  // the face (the lower face holds still on a brow take), and a cluster the take happens not to move is no
  // reference for the frames where it does.
  const Eigen::VectorXd motion = rig.maxDisplacement();
  std::vector<double> rigMotion(nc);
  for (int i = 0; i < nc; ++i) rigMotion[i] = motion[markerVertices[candidates[i]]];
  std::vector<double> sortedMotion = rigMotion;
  std::sort(sortedMotion.begin(), sortedMotion.end());
  const double motionLimit = sortedMotion[std::min<size_t>(sortedMotion.size() - 1, std::max<size_t>(count, nc / 2))];
  std::vector<std::pair<double, int>> score;
  for (int i = 0; i < nc; ++i) {
    if (rigMotion[i] > motionLimit) continue;
    std::vector<double> d;
    for (int j = 0; j < nc; ++j)
      if (j != i && both(i, j) >= minBoth) d.push_back(S(i, j));
    if (d.empty()) continue;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    score.push_back({d[d.size() / 2], i});
  }
  std::sort(score.begin(), score.end());
  auto spreadOf = [&](const std::vector<int>& c) {
    Eigen::MatrixXd P(static_cast<Eigen::Index>(c.size()), 3);
    for (size_t k = 0; k < c.size(); ++k)
      P.row(static_cast<Eigen::Index>(k)) = rig.neutral.row(markerVertices[candidates[c[k]]]);
    return pointSpread(P);
  };
  // Grow one cluster from the marker most rigid with the face at large: each step adds the admissible marker whose
  // distances to the cluster's members vary least (RMS), so the set is rigid within itself, not only a set of
  // markers that each move little (which may move in different directions).
  std::vector<int> best;
  std::vector<char> admissible(nc, 0), taken(nc, 0);
  for (const auto& entry : score) admissible[entry.second] = 1;
  if (!score.empty()) best.push_back(score.front().second), taken[score.front().second] = 1;
  std::vector<double> sumSq(nc, 0.0);  // per marker: sum of squared deviations to the cluster's members
  std::vector<int> seen(nc, 0);        // ... over members seen together with it often enough
  while (!best.empty() && !(static_cast<int>(best.size()) >= count && spreadOf(best) >= 0.1)) {
    const int last = best.back();
    int next = -1;
    double nextScore = std::numeric_limits<double>::infinity();
    for (int i = 0; i < nc; ++i) {
      if (!admissible[i] || taken[i]) continue;
      if (both(i, last) >= minBoth) sumSq[i] += S(i, last) * S(i, last), ++seen[i];
      if (seen[i] == 0) continue;
      const double rms = std::sqrt(sumSq[i] / seen[i]);
      if (rms < nextScore) nextScore = rms, next = i;
    }
    if (next < 0) break;
    best.push_back(next);
    taken[next] = 1;
  }
  if (static_cast<int>(best.size()) < 3 || spreadOf(best) < 0.1) {
    out.reason = "the markers the rig's poses move least (no rigid set with spread was found in the take)";
    return out;
  }
  const double bestScore = rigidityOf(S, best);
  for (int i : best) out.takeMarkers.push_back(candidates[i]);
  std::sort(out.takeMarkers.begin(), out.takeMarkers.end());
  out.takeRigidity = bestScore;
  out.rigRigidity = scale * markerSetRigidity(take, out.rigMarkers, options.maxFrames);
  const bool useTake =
      options.choice == StableChoice::Take || out.rigRigidity > options.preferTakeFactor * out.takeRigidity;
  const std::string numbers = "pair distances vary by " + fmt("%.3g", out.rigRigidity) + " (rig's choice) vs " +
                              fmt("%.3g", out.takeRigidity) + " (take's rigid cluster) rig units RMS";
  if (useTake) {
    out.markers = out.takeMarkers;
    out.used = StableChoice::Take;
    out.reason = "the take's rigid cluster " + names(take, out.markers) + ": " + numbers;
  } else {
    out.reason = "the markers the rig's poses move least " + names(take, out.markers) + ": " + numbers;
  }
  return out;
}

}  // namespace blendmap::core
