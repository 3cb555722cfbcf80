#include "ui/axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace blendmap::ui {

double niceStep(double lo, double hi, int maxTicks) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
  const double raw = (hi - lo) / std::max(1, maxTicks);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10.0 * p;
}

std::vector<double> niceTicks(double lo, double hi, int maxTicks) {
  std::vector<double> out;
  const double step = niceStep(lo, hi, maxTicks);
  if (step <= 0) return out;
  const double eps = step * 1e-6;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1.0) {
    const double v = k * step;
    out.push_back(std::fabs(v) < eps ? 0.0 : v);
  }
  return out;
}

AxisRange fitRange(const std::vector<const std::vector<float>*>& series, bool includeZero, int maxTicks) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* s : series)
    if (s)
      for (float v : *s)
        if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  if (includeZero && lo <= hi) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) {  // flat: a unit around the value (or 0..1 at zero)
    if (includeZero && hi == 0.0) return {0.0, 1.0};
    const double half = std::max(std::fabs(hi) * 0.1, 1e-6);
    lo -= half, hi += half;
  }
  const double step = niceStep(lo, hi, maxTicks);
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

std::string tickLabel(double value, double step) {
  char buf[32];
  if (step > 0 && (step < 1e-3 || std::fabs(value) >= 1e6)) {
    std::snprintf(buf, sizeof buf, "%.0e", value);
    return buf;
  }
  const int decimals = step >= 1 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

int FrameAxis::frameAt(float px) const {
  if (numFrames <= 0 || width <= 0) return 0;
  return std::clamp(static_cast<int>(std::floor((px - x0) / width * numFrames)), 0, numFrames - 1);
}

}  // namespace blendmap::ui
