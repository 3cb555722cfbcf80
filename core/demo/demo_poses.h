#pragma once
// The demo head's expression poses: local displacement fields over the neutral head mesh (head_mesher.h), named like
// ICT-FaceKit / ARKit blendshapes so that a Live Link Face CSV can drive the rig by name.
//
// Every field falls off with a compact smooth kernel (falloff.h), so a pose is exactly zero outside its region. The
// lids are not displaced by a field but re-cast: blink, wide and squint slide the lid rows over the eyeball
// (HeadMesh::skinPositions at another lid opening). The jaw poses rotate the vertices below the lip line about a hinge
// near the ears, each vertex following the jaw by a weight that fades over the cheek and lags on the lips. Each _R
// pose (and jawRight, mouthRight) is the exact mirror image of its left twin; symmetric poses are symmetrised.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/demo/head_mesher.h"

namespace blendmap::core::demo {

/// The poses of the demo rig in rig order (see makeDemoRig in demo_rig.h): names and deltas (each #V by 3, cm).
struct DemoPoses {
  std::vector<std::string> names;
  std::vector<Eigen::MatrixXd> deltas;
};

/// Builds the 45 poses of `mesh`, every displacement multiplied by `strength` (1: the full-strength expressions
/// described in demo_rig.h). Deterministic.
DemoPoses makeDemoPoses(const HeadMesh& mesh, double strength);

}  // namespace blendmap::core::demo
