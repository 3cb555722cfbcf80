#include "core/solve/bp_layout.h"

#include <algorithm>

#include "core/util/error.h"

namespace blendmap::core {

BpLayout::BpLayout(const LabelSet& labels) {
  const int P = labels.numPoses(), L = labels.size();
  shape_.poses = P;
  shape_.rows = P / 2;
  shape_.width = ((P + 15) / 16) * 16;
  if (shape_.width == 0) shape_.width = 16;
  const int S = shape_.size();
  valid_.assign(S, 0);
  labelOfLane_.assign(S, kPadding);
  poseA_.assign(S, -1.0f);
  poseB_.assign(S, -1.0f);
  laneOfLabel_.assign(L, -1);
  for (int r = 0; r < shape_.rows; ++r)
    for (int a = 0; a < P; ++a) {
      const int b = (a + r + 1) % P;
      const int l = labels.index(std::min(a, b), std::max(a, b));
      if (laneOfLabel_[l] >= 0) continue;  // even P: the last row repeats its first half
      const int lane = r * shape_.width + a;
      laneOfLabel_[l] = lane;
      labelOfLane_[lane] = l;
      valid_[lane] = 0x7fffffff;
      poseA_[lane] = static_cast<float>(a);
      poseB_[lane] = static_cast<float>(b);
    }
  for (int l = 0; l < L; ++l)
    if (laneOfLabel_[l] < 0) throw Error("internal: a label has no lane in the BP layout");
}

void BpLayout::gather(const float* compact, float* lanes, float padding) const {
  const int S = size();
  for (int j = 0; j < S; ++j) lanes[j] = labelOfLane_[j] == kPadding ? padding : compact[labelOfLane_[j]];
}

void BpLayout::scatter(const float* lanes, float* compact) const {
  const int L = numLabels();
  for (int l = 0; l < L; ++l) compact[l] = lanes[laneOfLabel_[l]];
}

}  // namespace blendmap::core
