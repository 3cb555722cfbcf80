#pragma once
// Comparing two rigs that hold the same face in different vertex orders (a glTF export, a Blender round trip).

#include <algorithm>
#include <vector>

#include "core/formats/rig.h"

namespace blendmap::test {

/// The largest distance, over the vertices v of `a` and each one's nearest neutral vertex w of `b`, between
/// a's and b's neutral positions and between every pose's displacements at v and w (rig units; poses in order).
inline double worstNearestVertexMismatch(const core::Rig& a, const core::Rig& b) {
  double worst = 0.0;
  for (int v = 0; v < a.numVertices(); ++v) {
    Eigen::Index w = 0;
    (b.neutral.rowwise() - a.neutral.row(v)).rowwise().squaredNorm().minCoeff(&w);
    worst = std::max(worst, (b.neutral.row(w) - a.neutral.row(v)).norm());
    for (int p = 0; p < a.numPoses() && p < b.numPoses(); ++p)
      worst = std::max(worst, (b.deltas[p].row(w) - a.deltas[p].row(v)).norm());
  }
  return worst;
}

/// For every vertex of `a`, the vertex of `b` at its place: the nearest in the neutral, and among vertices that
/// coincide there (within 1e-6 of the face's size: touching mesh parts that move apart, such as ICT-FaceKit's
/// eyelids), the one whose poses move like it. Brute force: #V_a x #V_b distances.
inline std::vector<int> nearestVertexMap(const core::Rig& a, const core::Rig& b) {
  std::vector<int> out(a.numVertices());
  const double tie = 1e-6 * a.diagonal();
  for (int v = 0; v < a.numVertices(); ++v) {
    const Eigen::VectorXd d = (b.neutral.rowwise() - a.neutral.row(v)).rowwise().norm();
    Eigen::Index w = 0;
    const double best = d.minCoeff(&w);
    double bestPoses = -1.0;
    for (Eigen::Index u = 0; u < d.size(); ++u) {
      if (d[u] > best + tie) continue;
      double poses = 0.0;
      for (int p = 0; p < a.numPoses() && p < b.numPoses(); ++p)
        poses += (b.deltas[p].row(u) - a.deltas[p].row(v)).squaredNorm();
      if (bestPoses < 0 || poses < bestPoses) bestPoses = poses, w = u;
    }
    out[v] = static_cast<int>(w);
  }
  return out;
}

}  // namespace blendmap::test
