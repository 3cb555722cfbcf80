#pragma once
// Blending pose sets over the mesh, with two variants of method.md's blend beside it.
//
//  - Partition (method.md): W_p(v) = sum_i phi_i(v) w_{i,p}, phi the Blender's normalised Gaussians; a feature
//    whose set lacks p contributes 0 to W_p, so a pose is diluted where neighbours chose other sets.
//  - PerPose (variant): W_p(v) = sum_{i: p in t_i} phi_i(v) w_{i,p} / sum_{i: p in t_i} phi_i(v), each pose's weight
//    averaged over the nearby features that chose it (0 where none did).
//  - Consensus off the surface (variant): vertices on mesh parts that hold no feature (ICT-FaceKit: teeth, gums,
//    eyeballs, lashes) or that no feature reaches along the surface within the blend's cut-off (the mouth socket)
//    get, from method.md's blend, the weights of the nearest features in space, mixing upper and lower lip. Instead
//    they take one consensus weight per pose, c_p = sum_i a_{i,p} w_{i,p} / sum_i a_{i,p} with a_{i,p} =
//    |delta_p(v_i)|^2 [p in t_i]: each pose's weight where it moves the markers most.
// Output vertex: P0(v) + sum_p W_p(v) delta_p(v).

#include <Eigen/Core>
#include <tuple>
#include <vector>

#include "core/blend/pose_set_weights.h"
#include "core/mesh/mesh_topology.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class SetBlendMode {
  Partition,  ///< method.md: plain partition of unity over features
  PerPose,    ///< each pose normalised over the features whose set contains it
};

/// The names of SetBlendMode (--blend, presets).
inline constexpr EnumNames<SetBlendMode, 2> kSetBlendModeNames{"blend mode",
                                                               {{
                                                                   {SetBlendMode::Partition, "partition"},
                                                                   {SetBlendMode::PerPose, "per-pose"},
                                                               }}};

struct PoseSetBlendOptions {
  /// How on-surface vertices combine their features' weights.
  SetBlendMode mode = SetBlendMode::Partition;
  /// Vertices on mesh parts without features take per-pose consensus weights (off: nearest features in space).
  bool consensusOffSurface = false;
  bool isDefault() const { return mode == SetBlendMode::Partition && !consensusOffSurface; }
};

class PoseSetBlender {
 public:
  /// The rig and blender must outlive this. `featureVertices` as given to the Blender.
  PoseSetBlender(const Rig& rig, const MeshTopology& topology, const Blender& blender,
                 const std::vector<int>& featureVertices, const PoseSetBlendOptions& options);

  const PoseSetBlendOptions& options() const { return options_; }
  /// The blended mesh (#V by 3, rig units).
  void blend(const PoseSetWeights& sets, Eigen::MatrixXd& out) const;
  /// Every pose's blended weight averaged over `vertices` (P).
  Eigen::VectorXd meanPoseWeights(const PoseSetWeights& sets, const std::vector<int>& vertices) const;
  /// The blended displacement of an on-surface vertex v is sum over out's (feature i, slot q, coefficient) of
  /// coefficient * delta_{pose(i, q)}(v): linear in the set weights (what the refit inverts).
  void coefficients(const PoseSetWeights& sets, int v, std::vector<std::tuple<int, int, double>>& out) const;
  /// Per-pose consensus weights c_p (P).
  Eigen::VectorXd consensus(const PoseSetWeights& sets) const;
  /// True for vertices on mesh parts that hold no feature.
  bool offSurface(int v) const { return offSurface_[v] != 0; }

 private:
  /// W_p(v) for the poses present at v: (pose, weight) pairs appended to `out`.
  void vertexWeights(const PoseSetWeights& sets, int v, std::vector<std::pair<int, double>>& out) const;
  const Rig& rig_;
  const Blender& blender_;
  PoseSetBlendOptions options_;
  std::vector<char> offSurface_;
  Eigen::MatrixXd influence_;  ///< F by P: |delta_p(v_i)|^2
};

}  // namespace blendmap::core
