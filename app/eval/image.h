#pragma once
// A small RGB raster for the evaluation plots and face renderings, with the drawing primitives they need: lines with
// thickness, filled circles and rectangles, text (stb_easy_font's 8-pixel vector font, drawn at integer scales), and
// PNG output (stb_image_write, Debian libstb-dev). Coordinates are pixels, origin top left. Colours are 8-bit; the
// palettes are app/palette's.

#include <cstdint>
#include <string>
#include <vector>

#include "app/palette/palette.h"

namespace blendmap::app {

using Rgb = palette::Rgb8;

class Image {
 public:
  Image(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }
  Rgb get(int x, int y) const;
  void set(int x, int y, Rgb c);
  /// Mixes `c` over the pixel with opacity `alpha` in [0, 1].
  void blend(int x, int y, Rgb c, double alpha);
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  void fillCircle(double cx, double cy, double radius, Rgb c);
  /// An anti-aliased line of the given thickness.
  void line(double x0, double y0, double x1, double y1, Rgb c, double thickness = 1.0);
  /// Text with its top-left corner at (x, y), `scale` pixels per font unit. Returns the width drawn.
  int text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  /// Width of `s` in pixels at `scale`.
  static int textWidth(const std::string& s, int scale = 1);
  /// Copies `other` with its top-left corner at (x, y).
  void paste(const Image& other, int x, int y);
  /// Writes a PNG; throws core::Error naming the path on failure.
  void writePng(const std::string& path) const;
  const std::vector<uint8_t>& pixels() const { return rgb_; }

 private:
  int w_, h_;
  std::vector<uint8_t> rgb_;
};

}  // namespace blendmap::app
