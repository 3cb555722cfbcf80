#include "render/shader_sources.h"

#include <stdexcept>

namespace blendmap::render {

std::string shaderSource(const std::string& name) {
  for (const ShaderSource& s : embeddedShaders())
    if (name == s.name) return s.text;
  throw std::runtime_error("internal: shader '" + name + "' is not embedded (is it in shaders/?)");
}

}  // namespace blendmap::render
