#pragma once
// The renderer interface: the app describes what one viewport shows (ViewContent, DrawStyle) and a Renderer draws
// it. GlRenderer (gl_renderer.h) is the OpenGL 3.3 core implementation; NullRenderer does no drawing and only
// performs the lazy-upload bookkeeping, so the app's logic and its upload behaviour are testable without a window.
//
// Viewport rectangles are in framebuffer pixels with the origin at the top-left (as ImGui lays windows out); the
// renderer converts to OpenGL's bottom-left convention itself.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/mesh_data.h"

namespace blendmap::render {

struct ViewRect {
  int x = 0, y = 0;           ///< top-left corner, framebuffer pixels from the window's top-left
  int width = 0, height = 0;  ///< pixels
};

/// How one viewport is drawn.
struct DrawStyle {
  bool showMesh = true;      ///< the face itself
  bool lit = true;           ///< shade with normals (off: the colours exactly, for pixel tests and colour picking)
  bool categorical = false;  ///< colours are categories (pose sets): one colour per triangle, no interpolation
  bool wireframe = false;    ///< polygon edges over the face
  Eigen::Vector3f wireColor{0.08f, 0.08f, 0.1f};
  Eigen::Vector3f background{0.16f, 0.17f, 0.20f};
  /// Points and lines are pulled towards the camera by this much NDC depth so markers on the skin are not hidden
  /// by the skin itself.
  float depthBias = 0.002f;
};

/// What one viewport shows; null layers are skipped. Layers are not owned.
struct ViewContent {
  MeshData* mesh = nullptr;
  std::vector<PointLayer*> points;
  std::vector<LineLayer*> lines;
};

/// Bytes and counts uploaded since construction (tests check that uploads are lazy).
struct UploadStats {
  long uploads = 0;  ///< buffer uploads (one per dirty field per layer)
  long bytes = 0;
  long draws = 0;  ///< drawView calls
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Starts a frame on a framebuffer of this size; clears it to `clear`.
  virtual void beginFrame(int fbWidth, int fbHeight, const Eigen::Vector3f& clear) = 0;
  /// Draws one viewport. Uploads the flagged fields of each layer first and clears their dirty bits.
  virtual void drawView(const ViewRect& rect, const OrbitCamera& camera, const ViewContent& content,
                        const DrawStyle& style) = 0;
  /// Reads the back buffer inside `rect` as RGBA8, rows from the top. Call before swapping buffers.
  virtual bool readPixels(const ViewRect& rect, std::vector<uint8_t>& rgba) = 0;
  /// Frees the GPU buffers of a layer that is going away.
  virtual void releaseLayer(uint64_t id) = 0;
  virtual UploadStats uploadStats() const = 0;
};

/// Draws nothing; clears dirty bits and counts what a real renderer would upload.
class NullRenderer : public Renderer {
 public:
  void beginFrame(int, int, const Eigen::Vector3f&) override {}
  void drawView(const ViewRect& rect, const OrbitCamera& camera, const ViewContent& content,
                const DrawStyle& style) override;
  bool readPixels(const ViewRect& rect, std::vector<uint8_t>& rgba) override;
  void releaseLayer(uint64_t) override {}
  UploadStats uploadStats() const override { return stats_; }

 private:
  UploadStats stats_;
};

/// Writes RGBA8 pixels (rows from the top) as a PNG. Returns false (and fills `error`) on failure.
bool writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba, std::string* error);

}  // namespace blendmap::render
