// The shared colour module (app/palette): the studio's pose-set colours, the colour ramps, and the eval figures'
// hashed and line colours. HSV claims are checked by converting back with a textbook RGB -> HSV, independent of the
// module's own HSV -> RGB.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "app/palette/palette.h"

using namespace blendmap;

namespace {
struct Hsv {
  double h, s, v;  ///< hue in turns [0, 1), saturation and value in [0, 1]
};

Hsv toHsv(double r, double g, double b) {
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0;
  if (d > 0) {
    if (mx == r)
      h = std::fmod((g - b) / d + 6.0, 6.0);
    else if (mx == g)
      h = (b - r) / d + 2.0;
    else
      h = (r - g) / d + 4.0;
  }
  return {h / 6.0, mx > 0 ? d / mx : 0.0, mx};
}

double turnDistance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}
}  // namespace

TEST(Palette, PoseSetColoursAreStableAndDistinct) {
  palette::PoseSetPalette p;
  const palette::Color a = p.color(17), b = p.color(900), a2 = p.color(17);
  EXPECT_EQ(a, a2) << "a pose set keeps its colour";
  EXPECT_NE(a, b);
  EXPECT_EQ(p.assigned(), 2);
  EXPECT_EQ(a, palette::categorical(0)) << "the first set seen gets the first colour";
  EXPECT_EQ(b, palette::categorical(1));
  std::set<std::tuple<int, int, int>> seen;
  for (int k = 0; k < 200; ++k) {
    const palette::Color c = palette::categorical(k);
    const float mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]});
    EXPECT_GT(mx - mn, 0.2f) << "palette colour " << k << " is too grey (markers and skin are grey/white)";
    seen.insert({int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)), int(std::lround(c[2] * 255))});
  }
  EXPECT_EQ(seen.size(), 200u) << "the first 200 pose sets get distinct 8-bit colours";
}

TEST(Palette, CategoricalHuesStepByTheGoldenAngle) {
  const double step = (std::sqrt(5.0) - 1.0) / 2.0;  // 1/phi turns, about 222.5 degrees
  for (int k = 0; k < 500; ++k) {
    const palette::Color c = palette::categorical(k);
    const Hsv hsv = toHsv(c[0], c[1], c[2]);
    const double want = std::fmod(0.04 + step * k, 1.0);
    // float hue arithmetic drifts by about k * 1e-7 turns
    EXPECT_LT(turnDistance(hsv.h, want), 1e-4) << "colour " << k;
    EXPECT_GE(hsv.s, 0.44);
    EXPECT_GE(hsv.v, 0.65);
  }
}

TEST(Palette, RampsAreClampedAndMonotoneInLightness) {
  EXPECT_EQ(palette::viridis(-1.0f), palette::viridis(0.0f));
  EXPECT_EQ(palette::viridis(5.0f), palette::viridis(1.0f));
  EXPECT_EQ(palette::viridis(std::nanf("")), palette::viridis(0.0f));
  float last = -1;
  for (int k = 0; k <= 10; ++k) {
    const palette::Color c = palette::viridis(k / 10.0f);
    const float l = 0.3f * c[0] + 0.59f * c[1] + 0.11f * c[2];
    EXPECT_GT(l, last);
    last = l;
  }
  EXPECT_GT(palette::errorRamp(1.0f)[0], palette::errorRamp(1.0f)[1]) << "large errors are red";
  EXPECT_GT(palette::errorRamp(0.0f)[1], palette::errorRamp(0.0f)[0]) << "small errors are green";
  EXPECT_EQ(palette::errorRamp(3.0f), palette::errorRamp(1.0f));
}

TEST(Palette, HashedColoursAreDeterministicAndInTheirSaturationAndValueBands) {
  std::set<uint64_t> masks;
  std::set<std::tuple<int, int, int>> seen;
  for (uint64_t key = 0; key < 2000; ++key) {
    const uint64_t mask = (uint64_t(1) << (key % 53)) | (uint64_t(1) << ((key * 7) % 61));  // like a pose-set mask
    const palette::Rgb8 c = palette::hashColor(mask), again = palette::hashColor(mask);
    EXPECT_EQ(std::make_tuple(c.r, c.g, c.b), std::make_tuple(again.r, again.g, again.b));
    const Hsv hsv = toHsv(c.r / 255.0, c.g / 255.0, c.b / 255.0);
    const double tol = 2.0 / 255.0;  // 8-bit rounding of each channel
    EXPECT_GE(hsv.v, 0.75 - tol);
    EXPECT_LE(hsv.v, 0.95 + tol);
    EXPECT_GE(hsv.s, 0.55 - 2 * tol);
    EXPECT_LE(hsv.s, 0.85 + 2 * tol);
    masks.insert(mask);
    seen.insert({c.r, c.g, c.b});
  }
  // 3600 hues by 100 saturations by 100 values: a collision among ~1500 sets is rare, and never more than a few.
  EXPECT_GE(seen.size() + 5, masks.size()) << "different sets get different colours";
}

TEST(Palette, LineColoursCycleAndTheFirstTenDiffer) {
  std::set<std::tuple<int, int, int>> firstTen;
  for (int i = 0; i < 10; ++i) {
    const palette::Rgb8 c = palette::lineColor(i);
    firstTen.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(firstTen.size(), 10u);
  for (int i = -40; i < 40; ++i) {
    const palette::Rgb8 a = palette::lineColor(i), b = palette::lineColor(i + 16);
    EXPECT_EQ(std::make_tuple(a.r, a.g, a.b), std::make_tuple(b.r, b.g, b.b)) << i;
  }
}
