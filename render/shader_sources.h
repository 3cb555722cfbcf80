#pragma once
// The GLSL of shaders/, embedded into the binary at build time (render/embed_shaders.cmake writes the table), so
// the renderer never looks for files at run time.

#include <string>
#include <vector>

namespace blendmap::render {

struct ShaderSource {
  const char* name;  ///< file name in shaders/, e.g. "mesh.vert.glsl"
  const char* text;  ///< its contents
};

/// Every embedded shader (generated).
const std::vector<ShaderSource>& embeddedShaders();
/// The text of one embedded shader; throws std::runtime_error naming it when absent.
std::string shaderSource(const std::string& name);

}  // namespace blendmap::render
