#include "app/palette/palette.h"

#include <algorithm>
#include <cmath>

namespace blendmap::palette {

namespace {
Color lerpTable(const float (*table)[3], int n, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * (n - 1);
  const int i = std::min(static_cast<int>(t), n - 2);
  const float u = t - i;
  Color c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - u) * table[i][k] + u * table[i + 1][k];
  return c;
}

/// HSV to RGB with the hue in sextants, `hp` in [0, 6) (0 red, 2 green, 4 blue), saturation and value in [0, 1].
/// In the caller's precision: the studio's colours are floats, the figures' hashed colours doubles.
template <typename T>
std::array<T, 3> hsvSextant(T hp, T s, T v) {
  const T c = v * s, x = c * (1 - std::fabs(std::fmod(hp, T(2)) - 1)), m = v - c;
  T r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return {r + m, g + m, b + m};
}
}  // namespace

Color viridis(float t) {
  static const float kViridis[][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                      {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                      {0.135f, 0.659f, 0.518f}, {0.267f, 0.749f, 0.441f}, {0.478f, 0.821f, 0.318f},
                                      {0.741f, 0.873f, 0.150f}, {0.993f, 0.906f, 0.144f}};
  return lerpTable(kViridis, 11, t);
}

Color errorRamp(float t) {
  static const float kRamp[][3] = {{0.10f, 0.65f, 0.30f}, {0.95f, 0.85f, 0.15f}, {0.85f, 0.12f, 0.10f}};
  return lerpTable(kRamp, 3, t);
}

Color skinColor() {
  return {0.74f, 0.72f, 0.70f};
}

Color categorical(int k) {
  static const float kSat[] = {0.62f, 0.85f, 0.45f};
  static const float kVal[] = {0.95f, 0.78f, 0.88f, 0.66f};
  float hue = 0.04f + 0.6180339887f * static_cast<float>(k);
  hue = hue - std::floor(hue);
  return hsvSextant(hue * 6.0f, kSat[k % 3], kVal[(k / 3) % 4]);
}

Rgb8 hashColor(uint64_t key) {
  uint64_t h = key * 0x9E3779B97F4A7C15ull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  const double hue = (h % 3600) / 10.0, s = 0.55 + 0.3 * ((h >> 12) % 100) / 100.0,
               v = 0.75 + 0.2 * ((h >> 20) % 100) / 100.0;
  const std::array<double, 3> c = hsvSextant(hue / 60.0, s, v);
  auto u = [](double t) { return static_cast<uint8_t>(std::lround(255 * t)); };
  return {u(c[0]), u(c[1]), u(c[2])};
}

Rgb8 lineColor(int i) {
  static const Rgb8 p[] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},   {255, 127, 14},
                           {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                           {188, 189, 34},  {23, 190, 207}, {0, 0, 0},       {120, 0, 160},
                           {0, 110, 90},    {200, 160, 0},  {90, 40, 0},     {0, 60, 160}};
  constexpr int n = sizeof p / sizeof p[0];
  return p[((i % n) + n) % n];
}

Color PoseSetPalette::color(int label) {
  auto it = index_.find(label);
  if (it == index_.end()) it = index_.emplace(label, static_cast<int>(index_.size())).first;
  return categorical(it->second);
}

}  // namespace blendmap::palette
