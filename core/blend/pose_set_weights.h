#pragma once
// Per-feature pose sets of any size (up to six poses) with their weights.
//
// The paper's labels are pairs {a, b} (FeatureWeights); the variants of pose_set_solver.h choose sets of three or
// four poses, and the blend-aware refit (blend_refit.h) re-solves the weights of any sets. pose_set_blender.h blends
// them over the mesh.
// A set is also a bit mask of its poses (pose p -> bit p), which needs P <= 64 (ICT-FaceKit: 57).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/blend/blender.h"
#include "core/formats/rig.h"
#include "core/model/label_set.h"

namespace blendmap::core {

/// One frame's pose sets: feature i uses poses[i*k .. i*k+k) (ascending) with weights[i*k .. i*k+k).
struct PoseSetWeights {
  int k = 0;                   ///< poses per set (0 = empty: not used)
  std::vector<int16_t> poses;  ///< F * k pose indices
  std::vector<float> weights;  ///< F * k weights
  bool empty() const { return k == 0; }
  int numFeatures() const { return k ? static_cast<int>(poses.size()) / k : 0; }
  /// Bit mask of feature i's poses (P <= 64).
  uint64_t mask(int i) const;
};

/// The paper's pair labels and weights as pose sets of two.
PoseSetWeights poseSetsFromPairs(const LabelSet& labels, const FeatureWeights& w);
/// Each feature's two heaviest poses (ties: lower index) as a pair label with their weights, for displays and files
/// that only know pairs.
FeatureWeights dominantPairs(const LabelSet& labels, const PoseSetWeights& sets);

}  // namespace blendmap::core
