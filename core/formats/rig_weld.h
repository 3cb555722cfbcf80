#pragma once
// Welding a rig's split vertices (issue 12). Exporters split vertices at UV seams and at flat-shaded edges (a 1,220
// vertex face can arrive as 6,912 vertices), which would make one surface point several features and cut the mesh's
// neighbourhoods apart. Two vertices are one when they coincide in the neutral *and* in every pose: lips that touch
// at rest but part in jawOpen stay apart.

#include <vector>

#include "core/formats/rig.h"

namespace blendmap::core {

struct WeldOptions {
  /// Vertices closer than this fraction of the neutral's bounding-box diagonal, in the neutral and in every pose, are
  /// one (float32 exports repeat positions bit for bit; the tolerance only absorbs rounding of a transform).
  double tolerance = 1e-7;
};

struct WeldResult {
  int welded = 0;             ///< vertices removed (input vertices minus output vertices)
  std::vector<int> newIndex;  ///< input vertex -> output vertex
};

/// Welds `rig` in place: the first vertex of each coincident group keeps its position (groups are numbered in the
/// order of their first vertex); faces are remapped, repeated corners dropped and faces left with fewer than three
/// corners removed.
WeldResult weldRig(Rig& rig, const WeldOptions& options = {});

}  // namespace blendmap::core
