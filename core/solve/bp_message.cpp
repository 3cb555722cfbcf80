#include "core/solve/bp_message.h"

#include <algorithm>
#include <limits>

namespace blendmap::core {

float fastMessage(const LabelSet& labels, const float* h, float ks, float* m, float* A, bool normalise) {
  const int L = labels.size();
  const int P = labels.numPoses();
  const int16_t* pa = labels.posesA().data();
  const int16_t* pb = labels.posesB().data();
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::fill(A, A + P, inf);
  float hmin = inf;
  for (int l = 0; l < L; ++l) {
    const float v = h[l];
    A[pa[l]] = std::min(A[pa[l]], v);
    A[pb[l]] = std::min(A[pb[l]], v);
    hmin = std::min(hmin, v);
  }
  const float far = 2.0f * ks + hmin;
  float mmin = inf;
  for (int l = 0; l < L; ++l) {
    const float v = std::min(std::min(h[l], ks + std::min(A[pa[l]], A[pb[l]])), far);
    m[l] = v;
    mmin = std::min(mmin, v);
  }
  if (normalise)
    for (int l = 0; l < L; ++l) m[l] -= mmin;
  return mmin;
}

float naiveMessage(const LabelSet& labels, const float* h, float ks, float* m, bool normalise) {
  const int L = labels.size();
  float mmin = std::numeric_limits<float>::infinity();
  for (int t = 0; t < L; ++t) {
    float best = std::numeric_limits<float>::infinity();
    for (int s = 0; s < L; ++s) best = std::min(best, h[s] + ks * static_cast<float>(labels.distance(s, t)));
    m[t] = best;
    mmin = std::min(mmin, best);
  }
  if (normalise)
    for (int t = 0; t < L; ++t) m[t] -= mmin;
  return mmin;
}

}  // namespace blendmap::core
