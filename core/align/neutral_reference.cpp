#include "core/align/neutral_reference.h"

#include <algorithm>
#include <cmath>

#include "core/align/alignment.h"
#include "core/util/format.h"

namespace blendmap::core {

Eigen::MatrixXd neutralReference(const Take& take, int first, int last) {
  const int nm = take.numMarkers();
  if (first == last) return take.positions[first];
  const Eigen::MatrixXd& base = take.positions[first];
  std::vector<Eigen::MatrixXd> frames;
  for (int f = first; f <= last; ++f) {
    const Eigen::MatrixXd& X = take.positions[f];
    std::vector<int> common;
    for (int m = 0; m < nm; ++m)
      if (take.present(f, m) && take.present(first, m)) common.push_back(m);
    if (f == first || common.size() < 3) {
      if (f == first) frames.push_back(X);
      continue;  // a frame that cannot be aligned to the first does not vote
    }
    Eigen::MatrixXd src(common.size(), 3), dst(common.size(), 3);
    for (size_t k = 0; k < common.size(); ++k) {
      src.row(static_cast<Eigen::Index>(k)) = X.row(common[k]);
      dst.row(static_cast<Eigen::Index>(k)) = base.row(common[k]);
    }
    const Eigen::Isometry3d T = fitRigid(src, dst);
    frames.push_back((X * T.linear().transpose()).rowwise() + T.translation().transpose());  // NaN rows stay NaN
  }
  Eigen::MatrixXd out(nm, 3);
  std::vector<double> v;
  for (int m = 0; m < nm; ++m)
    for (int k = 0; k < 3; ++k) {
      v.clear();
      for (const Eigen::MatrixXd& X : frames)
        if (!std::isnan(X(m, 0))) v.push_back(X(m, k));
      if (v.empty()) {
        out(m, k) = std::nan("");
        continue;
      }
      std::sort(v.begin(), v.end());
      const size_t h = v.size() / 2;
      out(m, k) = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
    }
  return out;
}

double markerNoiseLevel(const Take& take, int maxFrames) {
  const int nf = take.numFrames(), nm = take.numMarkers();
  if (nf < 3) return 0.0;
  const int stride = std::max(1, (nf - 2 + maxFrames - 1) / std::max(1, maxFrames));
  std::vector<double> d;
  for (int f = 1; f + 1 < nf; f += stride)
    for (int m = 0; m < nm; ++m)
      if (take.present(f - 1, m) && take.present(f, m) && take.present(f + 1, m))
        d.push_back(
            (take.positions[f + 1].row(m) - 2.0 * take.positions[f].row(m) + take.positions[f - 1].row(m)).norm());
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  // median |second difference| = 1.5382 (chi_3 median) * sqrt(6) sigma; one sample's RMS 3-D error = sqrt(3) sigma.
  return d[d.size() / 2] * std::sqrt(3.0) / (1.5382 * std::sqrt(6.0));
}

DisplacementDecision decideDisplacement(double neutralRms, double noiseLevel, double rigDiagonal,
                                        const DisplacementDecisionOptions& options) {
  DisplacementDecision out;
  out.noiseLevel = noiseLevel;
  out.threshold = std::max(options.noiseFactor * noiseLevel, options.diagonalFloor * rigDiagonal);
  out.takeNeutral = neutralRms > out.threshold;
  const std::string numbers = "the neutral fit's RMS " + fmt("%.3g", neutralRms) + " is " +
                              (out.takeNeutral ? "above " : "within ") + fmt("%.3g", out.threshold) + " (" +
                              fmt("%g", options.noiseFactor) + " x the take's noise " + fmt("%.3g", noiseLevel) +
                              ") rig units";
  out.reason = out.takeNeutral ? "from the take's neutral (an actor who is not the rig): " + numbers
                               : "from the rig's neutral (a take made on this rig): " + numbers;
  return out;
}

}  // namespace blendmap::core
