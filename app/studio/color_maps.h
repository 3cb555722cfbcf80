#pragma once
// Colour maps and the pose-set palette.
//
// Continuous values use viridis (perceptually uniform, readable in grey) for weights and a green-yellow-red ramp
// for errors. Pose sets are categories: each gets a colour from a golden-angle sequence of hues with alternating
// saturation and value, assigned the first time the set is seen and kept for the life of the palette, so a set
// keeps its colour from frame to frame and is the same colour in both halves of the compare view. None of the
// palette colours is white or grey, which the markers and unused skin use.

#include <Eigen/Core>
#include <unordered_map>

namespace blendmap::studio {

/// Viridis at t in [0, 1] (clamped), linear RGB.
Eigen::Vector3f viridis(float t);
/// Errors: green (0) through yellow to red (1), clamped.
Eigen::Vector3f errorRamp(float t);
/// The skin grey of vertices no colouring applies to.
Eigen::Vector3f skinColor();

class PoseSetPalette {
 public:
  /// The colour of a pose set (label index); assigns the next palette colour on first use.
  Eigen::Vector3f color(int label);
  /// The k-th colour of the sequence.
  static Eigen::Vector3f paletteColor(int k);
  int assigned() const { return static_cast<int>(index_.size()); }
  void clear() { index_.clear(); }

 private:
  std::unordered_map<int, int> index_;
};

}  // namespace blendmap::studio
