#pragma once
// Rigs from glTF 2.0 (.glb or .gltf; issue 12): what Blender exports shape keys as, and what many facial pipelines
// hand around. The rig is the first mesh that has morph targets (several primitives are merged into one vertex and
// face list, in order); its POSITION is the neutral and each target's POSITION the pose's displacement (glTF stores
// targets as displacements, so no subtraction). Pose names come from the mesh's `extras.targetNames` (Blender's and
// three.js' convention), else from the targets' POSITION accessor names, else `target<i>`. Sparse accessors are
// read. The transform of the first node that instances the mesh is applied (its linear part to the targets), so the
// rig sits where the scene puts it. Exported meshes are split at seams: the loader welds vertices that coincide in
// the neutral and every pose (rig_weld.h) and counts them in Rig::weldedVertices.

#include <string>

#include "core/formats/rig.h"

namespace blendmap::core {

/// Reads a .glb or .gltf rig. Throws Error naming the file and what is wrong: not glTF, no mesh with morph targets,
/// primitives whose target counts differ, a non-triangle primitive, non-float positions, fewer than two targets.
Rig loadGltfRig(const std::string& path);

/// True for paths ending in .glb or .gltf (any case).
bool isGltfPath(const std::string& path);

}  // namespace blendmap::core
