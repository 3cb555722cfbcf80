#pragma once
// BpSolver's internal arrangement of the L labels for messages, theta and beliefs (math/kernels.h, CirculantShape).
//
// Label {a, b} sits in row r = ((b - a) mod P) - 1 or ((a - b) mod P) - 1, whichever is below floor(P / 2), at lane a
// or b accordingly: row r, lane a holds {a, (a + r + 1) mod P}. For P = 57 (ICT-FaceKit): 28 rows of 64 lanes, 1,792
// floats for 1,596 labels. The public layout (unary costs, BpSolver::beliefs) stays LabelSet's a-major order;
// gather and scatter convert.

#include <vector>

#include "core/math/kernels.h"
#include "core/model/label_set.h"

namespace blendmap::core {

class BpLayout {
 public:
  BpLayout() = default;
  explicit BpLayout(const LabelSet& labels);

  /// Lanes in all (rows * width); a multiple of 16.
  int size() const { return shape_.size(); }
  int numLabels() const { return static_cast<int>(laneOfLabel_.size()); }
  simd::CirculantShape shape() const {
    simd::CirculantShape s = shape_;
    s.valid = valid_.data();
    return s;
  }
  int lane(int label) const { return laneOfLabel_[label]; }
  /// The label of a lane, or -1 on padding.
  int label(int lane) const { return labelOfLane_[lane] == kPadding ? -1 : labelOfLane_[lane]; }
  bool isPadding(int lane) const { return labelOfLane_[lane] == kPadding; }
  /// Per lane: the label, INT_MAX on padding (simd argminLabel), and its two poses as floats (addTemporal).
  const int* labelOfLane() const { return labelOfLane_.data(); }
  const float* lanePoseA() const { return poseA_.data(); }
  const float* lanePoseB() const { return poseB_.data(); }

  /// lanes[lane(l)] = compact[l]; padding lanes get `padding`.
  void gather(const float* compact, float* lanes, float padding) const;
  /// compact[l] = lanes[lane(l)].
  void scatter(const float* lanes, float* compact) const;

  static constexpr int kPadding = 0x7fffffff;

 private:
  simd::CirculantShape shape_;    ///< without `valid` (shape() fills it in, so copies stay valid)
  std::vector<int> valid_;        ///< 0x7fffffff real, 0 padding
  std::vector<int> laneOfLabel_;  ///< L
  std::vector<int> labelOfLane_;  ///< size(), kPadding on padding
  std::vector<float> poseA_, poseB_;
};

}  // namespace blendmap::core
