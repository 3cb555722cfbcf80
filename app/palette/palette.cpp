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
  // Cividis (Nunez, Anderton & Renslow 2018): dark blue through grey to yellow, lightness rising monotonically and
  // nearly the same ramp to protan and deutan viewers; six stops of the published map.
  static const float kCividis[][3] = {{0.000f, 0.133f, 0.306f}, {0.208f, 0.271f, 0.424f}, {0.400f, 0.412f, 0.439f},
                                      {0.580f, 0.557f, 0.467f}, {0.784f, 0.722f, 0.400f}, {0.996f, 0.910f, 0.220f}};
  return lerpTable(kCividis, 6, t);
}

Color skinColor() {
  return {0.74f, 0.72f, 0.70f};
}

// Changed is a saturated vermilion that protan and deutan viewers still see as darker and more saturated than the
// bluish grey of "kept"; both differ from the skin (no feature) by hue.
Color flipChangedColor() {
  return {0.90f, 0.30f, 0.05f};
}
Color flipSameColor() {
  return {0.52f, 0.58f, 0.68f};
}
Color flipFirstColor() {
  return {0.25f, 0.45f, 0.80f};
}

Rgb8 lineColor(int i) {
  static const Rgb8 p[] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},   {255, 127, 14},
                           {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                           {188, 189, 34},  {23, 190, 207}, {0, 0, 0},       {120, 0, 160},
                           {0, 110, 90},    {200, 160, 0},  {90, 40, 0},     {0, 60, 160}};
  constexpr int n = sizeof p / sizeof p[0];
  return p[((i % n) + n) % n];
}

Color lineColorF(int i) {
  const Rgb8 c = lineColor(i);
  return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f};
}

Rgb8 toRgb8(const Color& c) {
  auto u = [](float t) { return static_cast<uint8_t>(std::lround(255 * std::clamp(t, 0.0f, 1.0f))); };
  return {u(c[0]), u(c[1]), u(c[2])};
}

namespace {
double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double distanceLab(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

/// The palette: farthest-point sampling in OKLab of an sRGB grid (17 levels per channel), keeping colours of
/// lightness 0.50-0.90 and chroma >= 0.08 (no greys, so never the skin or the white markers; not so dark that
/// shading and the dark background swallow it). Starts at the candidate nearest a warm orange; ties go to the
/// lower grid index, so the table is the same in every build.
struct SlotTable {
  std::array<Color, kPoseSetSlots> colors{};
  std::array<std::array<double, kPoseSetSlots>, kPoseSetSlots> distance{};  ///< perceptualDistance of two slots
  double minDistance = 0.0;
};

SlotTable buildSlots() {
  constexpr int n = 16;
  std::vector<Color> cand;
  std::vector<std::array<double, 3>> lab;
  for (int r = 0; r <= n; ++r)
    for (int g = 0; g <= n; ++g)
      for (int b = 0; b <= n; ++b) {
        const Color c{r / float(n), g / float(n), b / float(n)};
        const std::array<double, 3> l = oklab(c);
        if (l[0] < 0.50 || l[0] > 0.90 || std::hypot(l[1], l[2]) < 0.08) continue;
        cand.push_back(c);
        lab.push_back(l);
      }
  const std::array<double, 3> anchor = oklab({0.9f, 0.4f, 0.1f});
  std::vector<double> nearest(cand.size());
  size_t pick = 0;
  for (size_t k = 0; k < cand.size(); ++k)
    if (distanceLab(lab[k], anchor) < distanceLab(lab[pick], anchor)) pick = k;
  SlotTable t;
  for (size_t k = 0; k < cand.size(); ++k) nearest[k] = distanceLab(lab[k], lab[pick]);
  t.colors[0] = cand[pick];
  for (int s = 1; s < kPoseSetSlots; ++s) {
    pick = static_cast<size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    t.colors[s] = cand[pick];
    for (size_t k = 0; k < cand.size(); ++k) nearest[k] = std::min(nearest[k], distanceLab(lab[k], lab[pick]));
  }
  t.minDistance = 1e9;
  for (int a = 0; a < kPoseSetSlots; ++a)
    for (int b = 0; b < kPoseSetSlots; ++b) {
      t.distance[a][b] = perceptualDistance(t.colors[a], t.colors[b]);
      if (a != b) t.minDistance = std::min(t.minDistance, t.distance[a][b]);
    }
  return t;
}

const SlotTable& slots() {
  static const SlotTable t = buildSlots();
  return t;
}

/// The j-th slot a set tries (j = 0 its preferred one): a stride through the table fixed by the key, so two sets
/// that want the same slot do not also try the same next ones.
int probeSlot(uint64_t key, int j) {
  const uint64_t h = splitmix(key);
  const int first = static_cast<int>(h % kPoseSetSlots);
  // kPoseSetSlots = 48 = 2^4 * 3: any odd stride not divisible by 3 visits every slot.
  static const int kStrides[] = {1, 5, 7, 11, 13, 17, 19, 23, 25, 29, 31, 35, 37, 41, 43, 47};
  const int stride = kStrides[(h >> 32) % 16];
  return static_cast<int>((first + static_cast<int64_t>(j) * stride) % kPoseSetSlots);
}
}  // namespace

std::array<double, 3> oklab(const Color& c) {
  const double r = srgbToLinear(c[0]), g = srgbToLinear(c[1]), b = srgbToLinear(c[2]);
  const double l = std::cbrt(0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b);
  const double m = std::cbrt(0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b);
  const double s = std::cbrt(0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b);
  return {0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s,
          1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s,
          0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s};
}

double perceptualDistance(const Color& a, const Color& b) {
  return distanceLab(oklab(a), oklab(b));
}

double relativeLuminance(const Color& c) {
  return 0.2126 * srgbToLinear(c[0]) + 0.7152 * srgbToLinear(c[1]) + 0.0722 * srgbToLinear(c[2]);
}

Color contrastOutline(const Color& under) {
  static const Color kDark{0.05f, 0.05f, 0.06f}, kLight{0.97f, 0.97f, 0.97f};
  const double y = relativeLuminance(under);
  const double onDark = (y + 0.05) / (relativeLuminance(kDark) + 0.05);
  const double onLight = (relativeLuminance(kLight) + 0.05) / (y + 0.05);
  return onDark >= onLight ? kDark : kLight;
}

uint64_t poseSetKey(int poseA, int poseB) {
  if (poseA > poseB) std::swap(poseA, poseB);
  if (poseA >= 0 && poseB < 64) return (uint64_t(1) << poseA) | (uint64_t(1) << poseB);
  // A pair's mask has two bits set, never the three top ones: the tag keeps pairs with a pose past 63 apart.
  return (uint64_t(0xE) << 60) | (static_cast<uint64_t>(static_cast<uint32_t>(poseA)) << 30) |
         static_cast<uint32_t>(poseB);
}

Color poseSetSlotColor(int slot) {
  return slots().colors[((slot % kPoseSetSlots) + kPoseSetSlots) % kPoseSetSlots];
}

double minPoseSetDistance() {
  return slots().minDistance;
}

int preferredSlot(uint64_t key) {
  return probeSlot(key, 0);
}

Color poseSetColor(uint64_t key) {
  return poseSetSlotColor(preferredSlot(key));
}

bool PoseSetColors::resolve(std::vector<uint64_t> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys == resolvedKeys_ && !slots_.empty()) return false;  // the app asks every UI frame
  resolvedKeys_ = keys;
  // Priority: the keys' hashes (then the keys), a fixed order unrelated to when or where a set was seen.
  std::sort(keys.begin(), keys.end(), [](uint64_t a, uint64_t b) {
    const uint64_t ha = splitmix(a ^ 0x5bd1e995ull), hb = splitmix(b ^ 0x5bd1e995ull);
    return ha != hb ? ha < hb : a < b;
  });
  const SlotTable& table = slots();
  std::array<int, kPoseSetSlots> users{};
  std::unordered_map<uint64_t, int> out;
  std::vector<uint64_t> displaced;
  // A slot clashes with the taken ones when it is nearer than kClashDistance to any of them (any two slots are
  // minPoseSetDistance() apart, but hues that close still read as "the same family" side by side on a face).
  auto clashes = [&](int s) {
    if (users[s]) return true;
    for (int t = 0; t < kPoseSetSlots; ++t)
      if (users[t] && table.distance[s][t] < kClashDistance) return true;
    return false;
  };
  // Every set in its preferred slot first, so that a displaced set never displaces one sitting in its own colour.
  for (uint64_t k : keys) {
    const int s = preferredSlot(k);
    if (!clashes(s)) {
      out[k] = s;
      users[s] = 1;
    } else {
      displaced.push_back(k);
    }
  }
  for (uint64_t k : displaced) {
    int best = -1;
    for (int j = 1; j < kPoseSetSlots && best < 0; ++j)  // the set's next slot that clashes with none
      if (!clashes(probeSlot(k, j))) best = probeSlot(k, j);
    for (int j = 0; j < kPoseSetSlots && best < 0; ++j)  // else its next free one
      if (users[probeSlot(k, j)] == 0) best = probeSlot(k, j);
    if (best < 0) {  // more sets than slots: share the least used slot, first in the set's own order
      best = preferredSlot(k);
      for (int j = 1; j < kPoseSetSlots; ++j)
        if (users[probeSlot(k, j)] < users[best]) best = probeSlot(k, j);
    }
    out[k] = best;
    ++users[best];
  }
  const bool changed = out != slots_;
  slots_ = std::move(out);
  return changed;
}

int PoseSetColors::slot(uint64_t key) const {
  auto it = slots_.find(key);
  return it != slots_.end() ? it->second : preferredSlot(key);
}

Color PoseSetColors::color(uint64_t key) const {
  return poseSetSlotColor(slot(key));
}

}  // namespace blendmap::palette
