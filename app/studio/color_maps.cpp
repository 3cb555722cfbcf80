#include "app/studio/color_maps.h"

#include <algorithm>
#include <cmath>

namespace blendmap::studio {

namespace {
Eigen::Vector3f lerpTable(const float (*table)[3], int n, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * (n - 1);
  const int i = std::min(static_cast<int>(t), n - 2);
  const float u = t - i;
  return (1 - u) * Eigen::Vector3f(table[i][0], table[i][1], table[i][2]) +
         u * Eigen::Vector3f(table[i + 1][0], table[i + 1][1], table[i + 1][2]);
}

Eigen::Vector3f hsv(float h, float s, float v) {
  h = h - std::floor(h);
  const float c = v * s, x = c * (1 - std::fabs(std::fmod(h * 6.0f, 2.0f) - 1)), m = v - c;
  Eigen::Vector3f rgb;
  switch (static_cast<int>(h * 6.0f) % 6) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  return rgb + Eigen::Vector3f::Constant(m);
}
}  // namespace

Eigen::Vector3f viridis(float t) {
  static const float kViridis[][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                      {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                      {0.135f, 0.659f, 0.518f}, {0.267f, 0.749f, 0.441f}, {0.478f, 0.821f, 0.318f},
                                      {0.741f, 0.873f, 0.150f}, {0.993f, 0.906f, 0.144f}};
  return lerpTable(kViridis, 11, t);
}

Eigen::Vector3f errorRamp(float t) {
  static const float kRamp[][3] = {{0.10f, 0.65f, 0.30f}, {0.95f, 0.85f, 0.15f}, {0.85f, 0.12f, 0.10f}};
  return lerpTable(kRamp, 3, t);
}

Eigen::Vector3f skinColor() {
  return {0.74f, 0.72f, 0.70f};
}

Eigen::Vector3f PoseSetPalette::paletteColor(int k) {
  static const float kSat[] = {0.62f, 0.85f, 0.45f};
  static const float kVal[] = {0.95f, 0.78f, 0.88f, 0.66f};
  const float hue = 0.04f + 0.6180339887f * static_cast<float>(k);
  return hsv(hue, kSat[k % 3], kVal[(k / 3) % 4]);
}

Eigen::Vector3f PoseSetPalette::color(int label) {
  auto it = index_.find(label);
  if (it == index_.end()) it = index_.emplace(label, static_cast<int>(index_.size())).first;
  return paletteColor(it->second);
}

}  // namespace blendmap::studio
