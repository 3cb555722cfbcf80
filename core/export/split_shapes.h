#pragma once
// Split shapes (issue 12, "split shapes, exact"): the local mapping exported as blendshapes a DCC plays back as a
// plain sum, instead of rig curves that only approximate it.
//
// The partition blend (method.md, "Blending the final mesh") is X(v) = P0(v) + sum_i sum_p phi_i(v) w_{i,p}
// delta_p(v), with phi_i the Blender's normalised Gaussian of feature i and w_{i,p} feature i's weight of pose p (0
// when its set lacks p). So:
//  - by features: one shape `pose@marker` per (feature i, pose p) the take uses, S_{i,p}(v) = phi_i(v) delta_p(v)
//    (non-zero only where phi_i reaches), keyed by w_{i,p}: the plain sum of the shapes at those weights is X
//    itself, to float rounding.
//  - by regions: features grouped into K regions connected in the feature graph (farthest-point seeds and their
//    graph Voronoi cells, edge length the neutral's distance), one shape `pose@regionN` per (region r, pose p) the
//    take uses, S_{r,p}(v) = (sum_{i in r} phi_i(v)) delta_p(v), with one weight per shape and frame re-fitted to X
//    in least squares over the rig's moving vertices, each in [0, 1] (math/bounded_qp.h): fewer curves for an
//    animator to edit, at a residual the result reports.
// Shapes hold only the vertices they move (glTF sparse targets keep them small).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/blend/blender.h"
#include "core/export/feature_labels.h"
#include "core/formats/rig.h"
#include "core/model/feature_graph.h"

namespace blendmap::core {

/// One split shape: a pose's displacement weighted by a feature's (or region's) share of the blend.
struct SplitShape {
  std::string name;           ///< `pose@marker` or `pose@regionN`
  int pose = 0;               ///< rig pose index
  std::vector<int> vertices;  ///< ascending rig vertex indices where the shape moves
  Eigen::MatrixXd deltas;     ///< vertices.size() by 3, rig units
};

struct SplitShapes {
  std::string kind;                       ///< "features" or "regions:K"
  std::vector<SplitShape> shapes;         ///< S shapes
  Eigen::MatrixXd curves;                 ///< frames by S, each shape's weight (unitless)
  std::vector<std::vector<int>> regions;  ///< regions only: the features (indices into FeatureLabels) of each
  double residualRms = 0.0;  ///< RMS over frames and moving vertices of |P0 + sum curves shapes - X|, rig units
  double residualMax = 0.0;  ///< the largest of those distances, rig units
};

/// Which split `--split` asks for: "features", "regions" (12 regions) or "regions:K".
struct SplitSpec {
  bool regions = false;
  int numRegions = 12;  ///< regions only; raised to the number of connected parts of the feature graph if below it
};

/// Parses a --split value. Throws Error saying what is accepted.
SplitSpec parseSplitSpec(const std::string& text);

/// Shapes and curves by features (exact). `blender` must be the run's (built on labels.vertices with its options).
/// `meshes` (frames, each #V by 3: mesh.pc2) only measure the residual; pass none to skip it. Throws Error when more
/// than `maxShapes` shapes would result (dense takes: use regions).
SplitShapes splitByFeatures(const Rig& rig, const Blender& blender, const FeatureLabels& labels,
                            const std::vector<Eigen::MatrixXd>& meshes, int maxShapes = 20000);

/// Shapes by regions, weights re-fitted to `meshes` (the blended meshes, one per frame of `labels`). `graph` is the
/// feature graph on labels.vertices.
SplitShapes splitByRegions(const Rig& rig, const Blender& blender, const FeatureGraph& graph,
                           const FeatureLabels& labels, const std::vector<Eigen::MatrixXd>& meshes, int numRegions);

/// Features grouped into at least `numRegions` regions (at most F), each connected in `graph`; deterministic.
/// `positions` F by 3 (the features' neutral positions). Region r lists its features ascending.
std::vector<std::vector<int>> featureRegions(const FeatureGraph& graph, const Eigen::MatrixXd& positions,
                                             int numRegions);

}  // namespace blendmap::core
