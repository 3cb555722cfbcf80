#include "app/eval/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace blendmap::app {

namespace {
std::string tickText(double v) {
  char buf[32];
  if (v != 0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
// "Nice" tick step for a range.
double niceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace

Image renderPlot(const Plot& pl) {
  Image img(pl.width, pl.height);
  const int left = 78, right = 190, top = 46, bottom = 52;
  const int pw = pl.width - left - right, ph = pl.height - top - bottom;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto tx = [&](double x) { return pl.logX ? std::log10(std::max(x, 1e-300)) : x; };
  for (const auto& s : pl.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (pl.logX && s.x[i] <= 0)) continue;
      x0 = std::min(x0, tx(s.x[i])), x1 = std::max(x1, tx(s.x[i]));
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  for (const auto& r : pl.references) y0 = std::min(y0, r.y), y1 = std::max(y1, r.y);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 <= x0) x0 -= 0.5, x1 += 0.5;
  if (y1 <= y0) y0 -= 0.5, y1 += 0.5;
  const double mx = 0.05 * (x1 - x0), my = 0.07 * (y1 - y0);
  x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  if (!pl.logX && x0 < 0 && x0 + mx >= 0) x0 = std::max(x0, -mx);
  if (pl.xMin < pl.xMax) x0 = tx(pl.xMin), x1 = tx(pl.xMax);
  if (pl.yMin < pl.yMax) y0 = pl.yMin, y1 = pl.yMax;
  auto sx = [&](double x) { return left + (tx(x) - x0) / (x1 - x0) * pw; };
  auto sy = [&](double y) { return top + (1.0 - (y - y0) / (y1 - y0)) * ph; };
  const Rgb axis{60, 60, 60}, grid{228, 228, 228};
  // Grid and ticks.
  const double ys = niceStep(y1 - y0, 6);
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-12; y += ys) {
    const double py = sy(y);
    img.line(left, py, left + pw, py, grid, 1.0);
    const std::string t = tickText(std::fabs(y) < 1e-12 * ys ? 0.0 : y);
    img.text(left - 6 - Image::textWidth(t), static_cast<int>(py) - 4, t, axis);
  }
  if (pl.logX) {
    for (int e = static_cast<int>(std::floor(x0)); e <= static_cast<int>(std::ceil(x1)); ++e)
      for (int m : {1, 2, 5}) {
        const double v = m * std::pow(10.0, e);
        if (std::log10(v) < x0 || std::log10(v) > x1) continue;
        const double px = sx(v);
        img.line(px, top, px, top + ph, grid, 1.0);
        const std::string t = tickText(v);
        img.text(static_cast<int>(px) - Image::textWidth(t) / 2, top + ph + 6, t, axis);
      }
  } else {
    const double xs = niceStep(x1 - x0, 7);
    for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-12; x += xs) {
      const double px = sx(x);
      img.line(px, top, px, top + ph, grid, 1.0);
      const std::string t = tickText(std::fabs(x) < 1e-12 * xs ? 0.0 : x);
      img.text(static_cast<int>(px) - Image::textWidth(t) / 2, top + ph + 6, t, axis);
    }
  }
  img.line(left, top + ph, left + pw, top + ph, axis, 1.2);
  img.line(left, top, left, top + ph, axis, 1.2);
  img.text(left, 10, pl.title, {0, 0, 0}, 2);
  img.text(left + pw / 2 - Image::textWidth(pl.xLabel) / 2, pl.height - 22, pl.xLabel, axis);
  // y label, written horizontally above the axis (the font has no rotation).
  img.text(4, top - 14, pl.yLabel, axis);
  for (const auto& r : pl.references) {
    const double py = sy(r.y);
    for (double x = left; x < left + pw; x += 10) img.line(x, py, std::min<double>(x + 5, left + pw), py, r.color, 1.4);
    img.text(left + pw - Image::textWidth(r.label) - 4, static_cast<int>(py) - 11, r.label, r.color);
  }
  // Series, clipped to the plot area by skipping points outside it.
  auto inside = [&](double px, double py) {
    return px >= left - 1 && px <= left + pw + 1 && py >= top - 1 && py <= top + ph + 1;
  };
  int legendY = top + 4;
  for (const auto& s : pl.series) {
    double px0 = 0, py0 = 0;
    bool have = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (pl.logX && s.x[i] <= 0)) {
        have = false;
        continue;
      }
      const double px = sx(s.x[i]), py = sy(s.y[i]);
      if (s.lines && have && inside(px, py) && inside(px0, py0)) img.line(px0, py0, px, py, s.color, s.thickness);
      if (s.markers && inside(px, py)) img.fillCircle(px, py, 3.2, s.color);
      if (i < s.pointLabels.size() && inside(px, py))
        img.text(static_cast<int>(px) + 5, static_cast<int>(py) - 10, s.pointLabels[i], s.color);
      px0 = px, py0 = py, have = true;
    }
    // Legend entry.
    img.line(left + pw + 12, legendY + 4, left + pw + 30, legendY + 4, s.color, 2.5);
    std::string name = s.name;
    if (Image::textWidth(name) > right - 40) name = name.substr(0, 26) + "..";
    img.text(left + pw + 34, legendY, name, {20, 20, 20});
    legendY += 13;
  }
  return img;
}

}  // namespace blendmap::app
