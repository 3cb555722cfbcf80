#include <cstdio>
#include <cstring>

#include "render/renderer.h"

// libstb (Debian) carries the implementation.
#include <stb_image_write.h>

namespace blendmap::render {

namespace {
template <typename Layer>
void account(Layer& layer, UploadStats& stats, const std::vector<std::pair<uint32_t, long>>& fields) {
  for (const auto& [bit, bytes] : fields)
    if (layer.dirty & bit) {
      ++stats.uploads;
      stats.bytes += bytes;
    }
  layer.dirty = 0;
}
}  // namespace

void NullRenderer::drawView(const ViewRect&, const OrbitCamera&, const ViewContent& content, const DrawStyle&) {
  ++stats_.draws;
  if (content.mesh) {
    MeshData& m = *content.mesh;
    const long vb = static_cast<long>(m.positions.size() * sizeof(float));
    account(m, stats_,
            {{kDirtyPositions, vb},
             {kDirtyNormals, vb},
             {kDirtyColors, vb},
             {kDirtyTriangles, static_cast<long>(m.triangles.size() * 4)},
             {kDirtyEdges, static_cast<long>(m.edges.size() * 4)}});
  }
  for (PointLayer* p : content.points)
    if (p)
      account(*p, stats_,
              {{kDirtyPositions, long(p->positions.size() * 4)},
               {kDirtyColors, long((p->colors.size() + p->outlines.size()) * 4)}});
  for (LineLayer* l : content.lines)
    if (l)
      account(*l, stats_,
              {{kDirtyPositions, long(l->positions.size() * 4)}, {kDirtyColors, long(l->colors.size() * 4)}});
}

bool NullRenderer::readPixels(const ViewRect& rect, std::vector<uint8_t>& rgba) {
  rgba.assign(static_cast<size_t>(rect.width) * rect.height * 4, 0);
  return true;
}

bool writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba, std::string* error) {
  if (width <= 0 || height <= 0 || rgba.size() < static_cast<size_t>(width) * height * 4) {
    if (error) *error = "no pixels to write";
    return false;
  }
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4)) {
    if (error) *error = path + ": cannot write the PNG (does the folder exist and is it writable?)";
    return false;
  }
  return true;
}

}  // namespace blendmap::render
