#pragma once
// Loading and saving rigs.
//
// A rig on disk is either
//  - a folder of OBJ files in which exactly one file name contains "neutral" (any case); every other OBJ is a pose
//    named by its file stem (ICT-FaceKit's folder and a folder with Neutral.obj both load as they are), or
//  - a `rig.json` manifest: {"neutral": "face.obj", "poses": ["smile_L.obj", ...]} or
//    {"neutral": ..., "poses": {"smile_L": "a.obj", ...}}; paths are relative to the manifest.
// Every pose must have the neutral's vertex count and faces; one that does not is an error naming the file.

#include <functional>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/util/limits.h"

namespace blendmap::core {

struct RigLoadOptions {
  /// Called after each mesh is read with (meshes read, meshes in all); return false to cancel (throws Cancelled).
  std::function<bool(int, int)> progress;
  /// Threads used to parse OBJ files (0 = hardware concurrency).
  int threads = 0;
  /// Memory bound (util/limits.h), checked from the OBJ files' sizes before any is parsed.
  ReadLimits limits;
};

/// Loads a rig folder or manifest. Throws Error with a message naming the file at fault. Non-manifold and
/// degenerate faces are not an error: they are counted in Rig::meshDefects.
Rig loadRig(const std::string& path, const RigLoadOptions& options = {});

/// Every file loadRig(path) reads, in the order it reads them: the manifest (if any), the neutral and the poses, or
/// the one glTF/FBX file. What the rig cache (rig_cache.h) hashes. Throws Error as loadRig does for a bad folder or
/// manifest.
std::vector<std::string> rigSourceFiles(const std::string& path);

/// Writes the rig as a folder of OBJs (neutral as `<neutralName>.obj`, which contains "neutral") plus a rig.json.
void saveRig(const Rig& rig, const std::string& folder);

}  // namespace blendmap::core
