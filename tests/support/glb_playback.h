#pragma once
// An oracle for our .glb exports that shares nothing with the writer (tinygltf): the GLB container, accessors
// (dense and sparse) and the weights animation read with nlohmann::json and byte arithmetic only, straight from the
// glTF 2.0 specification; then the morph targets played back as a plain blendshape sum, as any glTF client does.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmap::test {

struct GlbPlayback {
  Eigen::MatrixXd base;                  ///< #V by 3: POSITION of the first mesh's first primitive, metres
  std::vector<Eigen::MatrixXd> targets;  ///< per morph target, #V by 3 POSITION deltas (sparse ones expanded)
  std::vector<std::string> names;        ///< the mesh's extras.targetNames
  std::vector<double> times;             ///< the weights animation's keyframe times, seconds
  Eigen::MatrixXd weights;               ///< keys by targets
  std::string assetExtras;               ///< asset.extras as JSON text ("" when absent)
  int sparseTargets = 0;                 ///< how many targets were stored as sparse accessors

  /// base + sum_t weights(key, t) targets[t], #V by 3.
  Eigen::MatrixXd mesh(int key) const;
};

/// Parses the .glb at `path`; throws std::runtime_error naming what is malformed.
GlbPlayback readGlbPlayback(const std::string& path);

}  // namespace blendmap::test
