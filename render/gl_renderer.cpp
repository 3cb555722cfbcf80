#include "render/gl_renderer.h"

#include <type_traits>

#include <epoxy/gl.h>

#include <cmath>
#include <stdexcept>

#include "render/shader_sources.h"

namespace blendmap::render {

namespace {

unsigned compileShader(GLenum kind, const std::string& name) {
  const std::string text = shaderSource(name);
  const char* src = text.c_str();
  GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error("shader " + name + " does not compile: " + log);
  }
  return s;
}

unsigned linkProgram(const std::string& base) {
  GLuint vs = compileShader(GL_VERTEX_SHADER, base + ".vert.glsl");
  GLuint fs = compileShader(GL_FRAGMENT_SHADER, base + ".frag.glsl");
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error("shader program " + base + " does not link: " + log);
  }
  return p;
}

void setMatrix(GLuint program, const char* name, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, m.data());
}

}  // namespace

struct GlRenderer::Buffers {
  GLuint vao = 0;
  GLuint position = 0, normal = 0, color = 0, triangles = 0, edges = 0, outline = 0;
  GLsizei numTriangleIndices = 0, numEdgeIndices = 0, numVertices = 0;
  ~Buffers() {
    GLuint b[] = {position, normal, color, triangles, edges, outline};
    glDeleteBuffers(6, b);
    if (vao) glDeleteVertexArrays(1, &vao);
  }
};

GlRenderer::GlRenderer() {
  meshProgram_ = linkProgram("mesh");
  pointProgram_ = linkProgram("points");
  lineProgram_ = linkProgram("lines");
}

GlRenderer::~GlRenderer() {
  buffers_.clear();
  glDeleteProgram(meshProgram_);
  glDeleteProgram(pointProgram_);
  glDeleteProgram(lineProgram_);
}

std::string GlRenderer::contextDescription() {
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return "OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

GlRenderer::Buffers& GlRenderer::buffers(uint64_t id) {
  auto& slot = buffers_[id];
  if (!slot) {
    slot = std::make_unique<Buffers>();
    glGenVertexArrays(1, &slot->vao);
  }
  return *slot;
}

void GlRenderer::releaseLayer(uint64_t id) {
  buffers_.erase(id);
}

namespace {
void uploadAttribute(GLuint& buffer, GLuint location, const Points3f& data, UploadStats& stats) {
  if (!buffer) glGenBuffers(1, &buffer);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(data.size() * sizeof(float));
  glBufferData(GL_ARRAY_BUFFER, bytes, data.data(), GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  ++stats.uploads;
  stats.bytes += bytes;
}
void uploadIndices(GLuint& buffer, const std::vector<uint32_t>& data, UploadStats& stats) {
  if (!buffer) glGenBuffers(1, &buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer);
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(data.size() * sizeof(uint32_t));
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, bytes, data.data(), GL_STATIC_DRAW);
  ++stats.uploads;
  stats.bytes += bytes;
}
}  // namespace

void GlRenderer::uploadMesh(MeshData& m, Buffers& b) {
  glBindVertexArray(b.vao);
  if (m.dirty & kDirtyPositions) uploadAttribute(b.position, 0, m.positions, stats_);
  if (m.dirty & kDirtyNormals) uploadAttribute(b.normal, 1, m.normals, stats_);
  if (m.dirty & kDirtyColors) uploadAttribute(b.color, 2, m.colors, stats_);
  if (m.dirty & kDirtyTriangles) {
    uploadIndices(b.triangles, m.triangles, stats_);
    b.numTriangleIndices = static_cast<GLsizei>(m.triangles.size());
  }
  if (m.dirty & kDirtyEdges) {
    uploadIndices(b.edges, m.edges, stats_);
    b.numEdgeIndices = static_cast<GLsizei>(m.edges.size());
  }
  b.numVertices = static_cast<GLsizei>(m.positions.rows());
  m.dirty = 0;
}

template <typename Layer>
void GlRenderer::uploadSimple(Layer& l, Buffers& b) {
  glBindVertexArray(b.vao);
  if (l.dirty & kDirtyPositions) uploadAttribute(b.position, 0, l.positions, stats_);
  if (l.dirty & kDirtyColors) uploadAttribute(b.color, 2, l.colors, stats_);
  if constexpr (std::is_same_v<Layer, PointLayer>) {
    if (l.dirty & kDirtyColors) {
      // The rims belong to the colour field: one upload in the statistics, as NullRenderer counts it.
      const Points3f dark = l.colors * 0.25f;
      const Points3f& rims = l.outlines.rows() == l.colors.rows() ? l.outlines : dark;
      uploadAttribute(b.outline, 3, rims, stats_);
      --stats_.uploads;
    }
  }
  b.numVertices = static_cast<GLsizei>(std::min(l.positions.rows(), l.colors.rows()));
  l.dirty = 0;
}

void GlRenderer::beginFrame(int fbWidth, int fbHeight, const Eigen::Vector3f& clear) {
  fbWidth_ = fbWidth;
  fbHeight_ = fbHeight;
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fbWidth, fbHeight);
  glClearColor(clear.x(), clear.y(), clear.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void GlRenderer::drawView(const ViewRect& rect, const OrbitCamera& camera, const ViewContent& content,
                          const DrawStyle& style) {
  ++stats_.draws;
  if (rect.width <= 0 || rect.height <= 0) return;
  const GLint glY = fbHeight_ - (rect.y + rect.height);
  glViewport(rect.x, glY, rect.width, rect.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, glY, rect.width, rect.height);
  glClearColor(style.background.x(), style.background.y(), style.background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f proj = camera.projection(static_cast<float>(rect.width) / rect.height);

  if (content.mesh && content.mesh->numVertices() > 0) {
    MeshData& m = *content.mesh;
    Buffers& b = buffers(m.id);
    if (m.dirty) uploadMesh(m, b);
    glUseProgram(meshProgram_);
    setMatrix(meshProgram_, "uView", view);
    setMatrix(meshProgram_, "uProjection", proj);
    glUniform1i(glGetUniformLocation(meshProgram_, "uCategorical"), style.categorical ? 1 : 0);
    glUniform1i(glGetUniformLocation(meshProgram_, "uLit"), style.lit ? 1 : 0);
    glUniform3fv(glGetUniformLocation(meshProgram_, "uWireColor"), 1, style.wireColor.data());
    glBindVertexArray(b.vao);
    if (style.showMesh && b.numTriangleIndices > 0) {
      glUniform1i(glGetUniformLocation(meshProgram_, "uWire"), 0);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.triangles);
      glDrawElements(GL_TRIANGLES, b.numTriangleIndices, GL_UNSIGNED_INT, nullptr);
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (style.wireframe && b.numEdgeIndices > 0) {
      glUniform1i(glGetUniformLocation(meshProgram_, "uWire"), 1);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.edges);
      glDrawElements(GL_LINES, b.numEdgeIndices, GL_UNSIGNED_INT, nullptr);
    }
  }

  for (LineLayer* l : content.lines) {
    if (!l || l->positions.rows() == 0) continue;
    Buffers& b = buffers(l->id);
    if (l->dirty) uploadSimple(*l, b);
    glUseProgram(lineProgram_);
    setMatrix(lineProgram_, "uView", view);
    setMatrix(lineProgram_, "uProjection", proj);
    glUniform1f(glGetUniformLocation(lineProgram_, "uDepthBias"), style.depthBias);
    glBindVertexArray(b.vao);
    if (l->overlay) glDisable(GL_DEPTH_TEST);
    glDrawArrays(GL_LINES, 0, b.numVertices);
    glEnable(GL_DEPTH_TEST);
  }

  glEnable(GL_PROGRAM_POINT_SIZE);
  for (PointLayer* p : content.points) {
    if (!p || p->positions.rows() == 0) continue;
    Buffers& b = buffers(p->id);
    if (p->dirty) uploadSimple(*p, b);
    glUseProgram(pointProgram_);
    setMatrix(pointProgram_, "uView", view);
    setMatrix(pointProgram_, "uProjection", proj);
    glUniform1f(glGetUniformLocation(pointProgram_, "uPointSize"), p->size);
    glUniform1f(glGetUniformLocation(pointProgram_, "uDepthBias"), style.depthBias * 2.0f);
    glBindVertexArray(b.vao);
    if (p->overlay) glDisable(GL_DEPTH_TEST);
    glDrawArrays(GL_POINTS, 0, b.numVertices);
    glEnable(GL_DEPTH_TEST);
  }

  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fbWidth_, fbHeight_);
}

bool GlRenderer::readPixels(const ViewRect& rect, std::vector<uint8_t>& rgba) {
  if (rect.width <= 0 || rect.height <= 0) return false;
  std::vector<uint8_t> raw(static_cast<size_t>(rect.width) * rect.height * 4);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(rect.x, fbHeight_ - (rect.y + rect.height), rect.width, rect.height, GL_RGBA, GL_UNSIGNED_BYTE,
               raw.data());
  if (glGetError() != GL_NO_ERROR) return false;
  rgba.resize(raw.size());
  const size_t row = static_cast<size_t>(rect.width) * 4;
  for (int y = 0; y < rect.height; ++y)
    std::copy(raw.begin() + (rect.height - 1 - y) * row, raw.begin() + (rect.height - y) * row, rgba.begin() + y * row);
  for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
  return true;
}

}  // namespace blendmap::render
