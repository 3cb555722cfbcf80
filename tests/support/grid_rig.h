#pragma once
// A synthetic blendshape rig built in memory for the engine's tests: a gently curved grid of quads with smooth,
// localised random poses (sums of Gaussian bumps with random 3-D directions). Header-only.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "support/oracles.h"

namespace blendmap::test {

struct GridRigOptions {
  int rows = 20, cols = 20;
  double spacing = 1.0;
  int poses = 8;
  int bumpsPerPose = 2;
  double bumpSigmaMin = 4.0, bumpSigmaMax = 7.0;  ///< in grid cells
  double amplitudeMin = 0.5, amplitudeMax = 1.5;  ///< in grid cells
  double curvature = 0.01;                        ///< z = curvature * squared distance from the centre (cells)
  uint32_t seed = 1;
  /// Optional, one per pose: the column around which that pose's bumps are centred (+- 3 cells); empty = anywhere.
  std::vector<double> poseCentreColumn;
};

inline int gridVertex(const GridRigOptions& o, int r, int c) {
  return r * o.cols + c;
}

/// Every `step`-th vertex in both directions, starting at row and column 1: a regular marker layout.
inline std::vector<int> gridLattice(const GridRigOptions& o, int step) {
  std::vector<int> out;
  for (int r = 1; r < o.rows; r += step)
    for (int c = 1; c < o.cols; c += step) out.push_back(gridVertex(o, r, c));
  return out;
}

inline core::Rig makeGridRig(const GridRigOptions& o = {}) {
  core::Rig rig;
  rig.source = "grid";
  const int nv = o.rows * o.cols;
  rig.neutral.resize(nv, 3);
  const double cr = 0.5 * (o.rows - 1), cc = 0.5 * (o.cols - 1);
  for (int r = 0; r < o.rows; ++r)
    for (int c = 0; c < o.cols; ++c) {
      const double z = o.curvature * ((r - cr) * (r - cr) + (c - cc) * (c - cc));
      rig.neutral.row(gridVertex(o, r, c)) << c * o.spacing, r * o.spacing, z * o.spacing;
    }
  for (int r = 0; r + 1 < o.rows; ++r)
    for (int c = 0; c + 1 < o.cols; ++c) {
      for (int v : {gridVertex(o, r, c), gridVertex(o, r, c + 1), gridVertex(o, r + 1, c + 1), gridVertex(o, r + 1, c)})
        rig.faceIndices.push_back(v);
      rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
    }
  Rng rng(o.seed);
  for (int p = 0; p < o.poses; ++p) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nv, 3);
    for (int k = 0; k < o.bumpsPerPose; ++k) {
      const double r0 = rng.uniform(0, o.rows - 1);
      const double c0 =
          o.poseCentreColumn.empty() ? rng.uniform(0, o.cols - 1) : o.poseCentreColumn[p] + rng.uniform(-3.0, 3.0);
      const double s = rng.uniform(o.bumpSigmaMin, o.bumpSigmaMax);
      const double a = rng.uniform(o.amplitudeMin, o.amplitudeMax);
      Eigen::Vector3d u(rng.normal(), rng.normal(), rng.normal());
      u.normalize();
      for (int r = 0; r < o.rows; ++r)
        for (int c = 0; c < o.cols; ++c) {
          const double g = a * std::exp(-((r - r0) * (r - r0) + (c - c0) * (c - c0)) / (2 * s * s));
          d.row(gridVertex(o, r, c)) += g * o.spacing * u.transpose();
        }
    }
    rig.poseNames.push_back("pose" + std::to_string(p));
    rig.deltas.push_back(d);
  }
  return rig;
}

/// A take of the rig seen at `markers` (named v<index>, rig space): frame 0 the neutral, each later frame random pose
/// weights in [0, maxWeight].
inline core::Take makeGridTake(const core::Rig& rig, const std::vector<int>& markers, int frames, uint32_t seed,
                               double maxWeight = 0.4) {
  core::Take take;
  take.source = "grid-take";
  for (int v : markers) take.markerNames.push_back("v" + std::to_string(v));
  Rng rng(seed);
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.numPoses());
    if (f > 0)
      for (int p = 0; p < rig.numPoses(); ++p) w[p] = rng.uniform(0.0, maxWeight);
    const Eigen::MatrixXd mesh = rig.evaluate(w);
    Eigen::MatrixXd P(markers.size(), 3);
    for (size_t m = 0; m < markers.size(); ++m) P.row(static_cast<Eigen::Index>(m)) = mesh.row(markers[m]);
    take.positions.push_back(P);
    take.frameNumbers.push_back(f);
  }
  return take;
}

}  // namespace blendmap::test
