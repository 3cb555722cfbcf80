#pragma once
// Rigs from FBX (issue 12), read with Debian's assimp: blendshape channels arrive as assimp anim meshes (absolute
// positions per channel, turned into displacements here). Every mesh whose blend shapes are named like the first
// mesh's is merged (an exporter splits a face by material), triangulated; the transform of the node that instances
// each mesh is applied, so positions are in the file's world units (an FBX from Blender's default export is in
// centimetres: a rig made in metres arrives 100x larger, which alignment's similarity absorbs; a marker map by
// position must then be in those units too). Split vertices are welded as for glTF (rig_weld.h).

#include <string>

#include "core/formats/rig.h"

namespace blendmap::core {

/// Reads an .fbx rig. Throws Error naming the file and what is wrong: unreadable, no mesh with blend shapes, fewer
/// than two blend shapes, two shapes of one name.
Rig loadFbxRig(const std::string& path);

/// True for paths ending in .fbx (any case).
bool isFbxPath(const std::string& path);

}  // namespace blendmap::core
