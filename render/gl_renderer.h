#pragma once
// The OpenGL 3.3 core renderer (libepoxy for entry points): the face shaded with normals or unlit, an optional
// wireframe of the polygon edges, marker points and error lines. A current GL context is required from
// construction to destruction. Buffers live per layer id and are re-uploaded only when a layer's dirty bits say so.

#include <memory>
#include <string>
#include <unordered_map>

#include "render/renderer.h"

namespace blendmap::render {

class GlRenderer : public Renderer {
 public:
  /// Compiles the embedded shaders. Throws std::runtime_error with the GL info log when that fails.
  GlRenderer();
  ~GlRenderer() override;
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  void beginFrame(int fbWidth, int fbHeight, const Eigen::Vector3f& clear) override;
  void drawView(const ViewRect& rect, const OrbitCamera& camera, const ViewContent& content,
                const DrawStyle& style) override;
  bool readPixels(const ViewRect& rect, std::vector<uint8_t>& rgba) override;
  void releaseLayer(uint64_t id) override;
  UploadStats uploadStats() const override { return stats_; }

  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)" and the like.
  static std::string contextDescription();

 private:
  struct Buffers;
  Buffers& buffers(uint64_t id);
  void uploadMesh(MeshData& m, Buffers& b);
  template <typename Layer>
  void uploadSimple(Layer& l, Buffers& b);
  unsigned meshProgram_ = 0, pointProgram_ = 0, lineProgram_ = 0;
  int fbWidth_ = 0, fbHeight_ = 0;
  std::unordered_map<uint64_t, std::unique_ptr<Buffers>> buffers_;
  UploadStats stats_;
};

}  // namespace blendmap::render
