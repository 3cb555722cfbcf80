#pragma once
// Pose-set labels t = (0, a, b): the neutral plus two distinct poses a < b (method.md, "Labels").
//
// Poses are numbered 0..P-1 here (P = n-1, the neutral is implicit). Labels are numbered a-major:
// (0,1), (0,2), ..., (0,P-1), (1,2), ... so there are L = P(P-1)/2 of them (ICT-FaceKit: P = 57, L = 1596).

#include <cstdint>
#include <vector>

namespace blendmap::core {

class LabelSet {
 public:
  LabelSet() = default;
  explicit LabelSet(int numPoses);

  int size() const { return static_cast<int>(a_.size()); }
  int numPoses() const { return numPoses_; }
  int poseA(int label) const { return a_[label]; }
  int poseB(int label) const { return b_[label]; }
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

}  // namespace blendmap::core
