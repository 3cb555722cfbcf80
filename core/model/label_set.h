#pragma once
// Pose-set labels t = (0, a, b): the neutral plus two distinct poses a < b (method.md, "Labels").
//
// Poses are numbered 0..P-1 here (P = n-1, the neutral is implicit). Labels are numbered a-major:
// (0,1), (0,2), ..., (0,P-1), (1,2), ... so there are L = P(P-1)/2 of them (ICT-FaceKit: P = 57, L = 1596).

#include <cassert>
#include <cstdint>
#include <vector>

namespace blendmap::core {

class LabelSet {
 public:
  LabelSet() = default;
  explicit LabelSet(int numPoses);

  int size() const { return static_cast<int>(a_.size()); }
  int numPoses() const { return numPoses_; }
  bool valid(int label) const { return label >= 0 && label < size(); }
  int poseA(int label) const {
    assert(valid(label));
    return a_[label];
  }
  int poseB(int label) const {
    assert(valid(label));
    return b_[label];
  }
  /// Label of the unordered pair {a, b} (a != b).
  int index(int a, int b) const;
  /// Hamming distance between the pose sets (method.md's S): 2 - |shared poses|, in {0, 1, 2}.
  int distance(int l1, int l2) const {
    int shared = (a_[l1] == a_[l2]) + (a_[l1] == b_[l2]) + (b_[l1] == a_[l2]) + (b_[l1] == b_[l2]);
    return 2 - shared;
  }
  bool contains(int label, int pose) const { return a_[label] == pose || b_[label] == pose; }

  const std::vector<int16_t>& posesA() const { return a_; }
  const std::vector<int16_t>& posesB() const { return b_; }

 private:
  int numPoses_ = 0;
  std::vector<int16_t> a_, b_;
};

/// Checks a label a solver chose before anything indexes with it. A label outside 0..L-1 (BP's argmin returns
/// its "none" value when every belief is NaN, as a take coordinate of 1e20 once made them) means the costs were not
/// finite: a programming error or input the readers should have refused. Asserts in debug builds; in release
/// builds throws Error naming the feature and the frame index (when >= 0), so nothing reads out of bounds.
void requireValidLabel(const LabelSet& labels, int label, int feature, int frameIndex);

}  // namespace blendmap::core
