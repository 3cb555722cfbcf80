#include "app/eval/image.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>

namespace blendmap::app {

Image::Image(int width, int height, Rgb bg) : w_(width), h_(height), rgb_(static_cast<size_t>(width) * height * 3) {
  for (size_t i = 0; i < rgb_.size(); i += 3) rgb_[i] = bg.r, rgb_[i + 1] = bg.g, rgb_[i + 2] = bg.b;
}

Rgb Image::get(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * w_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const size_t i = (static_cast<size_t>(y) * w_ + x) * 3;
  rgb_[i] = c.r, rgb_[i + 1] = c.g, rgb_[i + 2] = c.b;
}

void Image::blend(int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_ || a <= 0) return;
  a = std::min(1.0, a);
  const size_t i = (static_cast<size_t>(y) * w_ + x) * 3;
  auto mix = [&](uint8_t& d, uint8_t s) { d = static_cast<uint8_t>(std::lround(d * (1 - a) + s * a)); };
  mix(rgb_[i], c.r), mix(rgb_[i + 1], c.g), mix(rgb_[i + 2], c.b);
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(h_, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(w_, x1); ++x) set(x, y, c);
}

void Image::fillCircle(double cx, double cy, double r, Rgb c) {
  for (int y = static_cast<int>(cy - r - 1); y <= static_cast<int>(cy + r + 1); ++y)
    for (int x = static_cast<int>(cx - r - 1); x <= static_cast<int>(cx + r + 1); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      blend(x, y, c, std::clamp(r + 0.5 - d, 0.0, 1.0));
    }
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, double t) {
  // Coverage of a capsule of half-width t/2 around the segment, sampled per pixel in its bounding box.
  const double hw = 0.5 * t;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - hw - 1)),
            xb = static_cast<int>(std::ceil(std::max(x0, x1) + hw + 1));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - hw - 1)),
            yb = static_cast<int>(std::ceil(std::max(y0, y1) + hw + 1));
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int y = std::max(0, ya); y <= std::min(h_ - 1, yb); ++y)
    for (int x = std::max(0, xa); x <= std::min(w_ - 1, xb); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double s = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - s * dx, py - s * dy);
      const double cover = std::clamp(hw + 0.5 - d, 0.0, 1.0);
      if (cover > 0) blend(x, y, c, cover);
    }
}

int Image::textWidth(const std::string& s, int scale) {
  return stb_easy_font_width(const_cast<char*>(s.c_str())) * scale;
}

int Image::text(int x, int y, const std::string& s, Rgb c, int scale) {
  static thread_local std::vector<char> buffer(1 << 16);
  unsigned char col[4] = {c.r, c.g, c.b, 255};
  const int quads =
      stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), col, buffer.data(), static_cast<int>(buffer.size()));
  // Each vertex: x, y, z (floats) and a colour (4 bytes): 16 bytes; 4 vertices per quad.
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(buffer.data() + q * 64);
    const float* v2 = reinterpret_cast<const float*>(buffer.data() + q * 64 + 32);
    fillRect(x + static_cast<int>(v0[0] * scale), y + static_cast<int>(v0[1] * scale),
             x + static_cast<int>(v2[0] * scale), y + static_cast<int>(v2[1] * scale), c);
  }
  return textWidth(s, scale);
}

void Image::paste(const Image& o, int x0, int y0) {
  for (int y = 0; y < o.h_; ++y)
    for (int x = 0; x < o.w_; ++x) set(x0 + x, y0 + y, o.get(x, y));
}

void Image::writePng(const std::string& path) const {
  if (!stbi_write_png(path.c_str(), w_, h_, 3, rgb_.data(), w_ * 3))
    throw core::Error(path + ": cannot write the PNG (is the folder writable?)");
}

}  // namespace blendmap::app
