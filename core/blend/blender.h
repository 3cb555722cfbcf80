#pragma once
// Blending per-feature pose weights into the whole mesh (method.md, "Blending the final mesh").
//
// Every vertex v gets W_p(v) = sum_i phi_i(v) w_{i,p}, phi a normalised Gaussian of the distance from v to feature
// i's vertex on the neutral: geodesic (along mesh edges) where the feature is reachable within the cut-off, so the
// lower lip does not take the upper lip's weights, and Euclidean for parts the surface does not connect (teeth,
// eyes). Each vertex keeps its `maxFeatures` nearest features. Output vertex: P0(v) + sum_p W_p(v) delta_p(v). In
// dense mode (`ownVertex`) a feature's vertex takes that feature's weights directly.

#include <Eigen/Core>
#include <vector>

#include "core/formats/rig.h"
#include "core/mesh/mesh_topology.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {

struct BlendOptions {
  /// Gaussian sigma as a multiple of the median distance from a feature to its nearest other feature.
  double radius = 1.0;
  /// Features contributing to each vertex (the nearest ones).
  int maxFeatures = 8;
  /// Use geodesic distances on the surface where a feature is reachable (off: Euclidean everywhere).
  bool geodesic = true;
  /// Dense mode: a vertex that is a feature takes that feature's weights only.
  bool ownVertex = false;
};

/// One frame's per-feature weights: the chosen label and its two weights (w0 = 1 - wa - wb).
struct FeatureWeights {
  std::vector<int> labels;    ///< F
  std::vector<float> wa, wb;  ///< F
};

class Blender {
 public:
  Blender(const Rig& rig, const MeshTopology& topology, const std::vector<int>& featureVertices,
          const BlendOptions& options = {});

  /// The blended mesh, #V by 3, rig units.
  void blend(const LabelSet& labels, const FeatureWeights& w, Eigen::MatrixXd& out) const;
  /// Blended positions of a few vertices only (k by 3).
  Eigen::MatrixXd blendVertices(const LabelSet& labels, const FeatureWeights& w,
                                const std::vector<int>& vertices) const;
  /// W_p(v) of one pose over all vertices (#V).
  Eigen::VectorXf poseWeightField(const LabelSet& labels, const FeatureWeights& w, int pose) const;
  /// Every pose's W_p averaged over the moving vertices (P values): the curves an animator keys on a rig.
  Eigen::VectorXd meanPoseWeights(const LabelSet& labels, const FeatureWeights& w) const;
  /// The feature with the largest phi at vertex v (the one that "owns" it), or -1.
  int dominantFeature(int v) const;
  /// Gaussian sigma used, rig units.
  double sigma() const { return sigma_; }
  /// Calls f(feature, phi) for every feature contributing to vertex v (phi sums to 1 over them).
  template <typename F>
  void forEachWeight(int v, F&& f) const {
    for (int k = offsets_[v]; k < offsets_[v + 1]; ++k) f(features_[k], phi_[k]);
  }

 private:
  const Rig& rig_;
  double sigma_ = 1.0;
  std::vector<int> offsets_;     ///< #V+1
  std::vector<int> features_;    ///< contributing features per vertex
  std::vector<float> phi_;       ///< their normalised weights
  std::vector<double> meanPhi_;  ///< per feature: mean of phi over the moving vertices
};

}  // namespace blendmap::core
