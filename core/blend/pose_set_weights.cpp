#include "core/blend/pose_set_weights.h"

#include <algorithm>

namespace blendmap::core {

uint64_t PoseSetWeights::mask(int i) const {
  uint64_t m = 0;
  for (int q = 0; q < k; ++q) m |= uint64_t(1) << poses[static_cast<size_t>(i) * k + q];
  return m;
}

PoseSetWeights poseSetsFromPairs(const LabelSet& labels, const FeatureWeights& w) {
  PoseSetWeights s;
  s.k = 2;
  const size_t nf = w.labels.size();
  s.poses.resize(2 * nf);
  s.weights.resize(2 * nf);
  for (size_t i = 0; i < nf; ++i) {
    s.poses[2 * i] = static_cast<int16_t>(labels.poseA(w.labels[i]));
    s.poses[2 * i + 1] = static_cast<int16_t>(labels.poseB(w.labels[i]));
    s.weights[2 * i] = w.wa[i];
    s.weights[2 * i + 1] = w.wb[i];
  }
  return s;
}

FeatureWeights dominantPairs(const LabelSet& labels, const PoseSetWeights& sets) {
  FeatureWeights out;
  const int nf = sets.numFeatures(), k = sets.k;
  out.labels.resize(nf);
  out.wa.resize(nf);
  out.wb.resize(nf);
  for (int i = 0; i < nf; ++i) {
    const int16_t* p = sets.poses.data() + static_cast<size_t>(i) * k;
    const float* w = sets.weights.data() + static_cast<size_t>(i) * k;
    int q1 = 0, q2 = k > 1 ? 1 : 0;
    if (k > 1 && (w[q2] > w[q1] || (w[q2] == w[q1] && p[q2] < p[q1]))) std::swap(q1, q2);
    for (int q = 2; q < k; ++q) {
      if (w[q] > w[q1])
        q2 = q1, q1 = q;
      else if (w[q] > w[q2])
        q2 = q;
    }
    int a = p[q1], b = k > 1 ? p[q2] : (p[q1] == 0 ? 1 : 0);
    float wa = w[q1], wb = k > 1 ? w[q2] : 0.0f;
    if (a > b) std::swap(a, b), std::swap(wa, wb);
    out.labels[i] = labels.index(a, b);
    out.wa[i] = wa;
    out.wb[i] = wb;
  }
  return out;
}

}  // namespace blendmap::core
