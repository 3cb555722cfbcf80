#pragma once
// Comparing two rigs that hold the same face in different vertex orders (a glTF export, a Blender round trip).

#include <algorithm>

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

}  // namespace blendmap::test
