#include "core/demo/demo_rig.h"

#include "core/demo/demo_poses.h"

namespace blendmap::core {

Rig makeDemoRig(const DemoRigOptions& options) {
  const demo::HeadMesh mesh(options);
  const demo::DemoPoses poses = demo::makeDemoPoses(mesh, options.poseStrength);
  Rig rig;
  rig.source = "demo";
  rig.neutralName = "neutral";
  rig.neutral = mesh.neutral() * options.scale;
  rig.poseNames = poses.names;
  for (const auto& d : poses.deltas) rig.deltas.push_back(d * options.scale);
  rig.faceOffsets = mesh.faceOffsets();
  rig.faceIndices = mesh.faceIndices();
  return rig;
}

}  // namespace blendmap::core
