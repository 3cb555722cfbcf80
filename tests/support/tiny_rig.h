#pragma once
// A small rig written as OBJ files, for tests that go through files and the CLI: a curved 16 x 16 grid (256
// vertices, quads) with six smooth, localised poses, and a matching synthetic take.

#include <string>

namespace blendmap::test {

/// Writes neutral.obj and six pose OBJs into `folder` (created). Returns the folder.
std::string writeTinyRig(const std::string& folder);

/// Writes a long-CSV take of `frames` frames for the tiny rig, markers named v<index> on a spread of vertices, in
/// rig space. Returns the path.
std::string writeTinyTake(const std::string& path, int frames = 40);

}  // namespace blendmap::test
