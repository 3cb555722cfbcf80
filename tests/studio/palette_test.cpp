// The shared colour module (app/palette): pose-set colours (the studio's and the eval figures'), the colour ramps and
// the line colours. Perceptual claims are checked with CIE L*a*b* and WCAG formulas written here, independent of the
// module's OKLab.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "app/palette/palette.h"

using namespace blendmap;

namespace {
// CIE L*a*b* (D65) from sRGB: an oracle independent of the module's OKLab.
std::array<double, 3> cieLab(const palette::Color& c) {
  auto lin = [](double u) { return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); };
  const double r = lin(c[0]), g = lin(c[1]), b = lin(c[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047, y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  auto f = [](double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

double deltaE76(const palette::Color& p, const palette::Color& q) {
  const auto a = cieLab(p), b = cieLab(q);
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double wcagContrast(const palette::Color& p, const palette::Color& q) {
  auto lum = [](const palette::Color& c) {
    auto lin = [](double u) { return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); };
    return 0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2]);
  };
  const double a = lum(p), b = lum(q);
  return (std::max(a, b) + 0.05) / (std::min(a, b) + 0.05);
}

/// `n` distinct pose sets of a rig with `poses` poses, drawn with a fixed seed.
std::vector<uint64_t> randomSets(std::mt19937& rng, int n, int poses) {
  std::set<uint64_t> keys;
  std::uniform_int_distribution<int> pick(0, poses - 1);
  while (static_cast<int>(keys.size()) < n) {
    const int a = pick(rng), b = pick(rng);
    if (a != b) keys.insert(palette::poseSetKey(a, b));
  }
  return {keys.begin(), keys.end()};
}

double minPairwise(const std::vector<palette::Color>& c, double (*dist)(const palette::Color&, const palette::Color&)) {
  double m = 1e9;
  for (size_t i = 0; i < c.size(); ++i)
    for (size_t j = i + 1; j < c.size(); ++j) m = std::min(m, dist(c[i], c[j]));
  return m;
}
}  // namespace

TEST(Palette, PoseSetSlotsArePerceptuallySpacedAndNotGreyOrSkin) {
  std::vector<palette::Color> slots;
  for (int s = 0; s < palette::kPoseSetSlots; ++s) slots.push_back(palette::poseSetSlotColor(s));
  EXPECT_GE(palette::minPoseSetDistance(), 0.09) << "OKLab; 0.02 is about just noticeable";
  EXPECT_NEAR(minPairwise(slots, palette::perceptualDistance), palette::minPoseSetDistance(), 1e-12);
  // The independent oracle: CIE76 Delta E over 9 (1 is just noticeable; ~10 reads as a different colour at a glance).
  EXPECT_GE(minPairwise(slots, deltaE76), 9.0);
  const palette::Color skin = palette::skinColor(), white{0.97f, 0.97f, 0.97f};
  for (const palette::Color& c : slots) {
    const auto lab = cieLab(c);
    EXPECT_GE(std::hypot(lab[1], lab[2]), 15.0) << "no greys (markers and skin are grey and white)";
    EXPECT_GE(deltaE76(c, skin), 12.0);
    EXPECT_GE(deltaE76(c, white), 12.0);
  }
}

TEST(Palette, ASetsColourIsAFunctionOfTheSetInAnyRunAndOrder) {
  EXPECT_EQ(palette::poseSetKey(3, 7), palette::poseSetKey(7, 3));
  EXPECT_EQ(palette::poseSetKey(3, 7), (uint64_t(1) << 3) | (uint64_t(1) << 7)) << "eval's pose-set mask";
  EXPECT_NE(palette::poseSetKey(3, 70), palette::poseSetKey(3, 71));
  EXPECT_NE(palette::poseSetKey(70, 3), palette::poseSetKey(6, 3));
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<uint64_t> sets = randomSets(rng, 39, 57);
    palette::PoseSetColors first, second;
    EXPECT_TRUE(first.resolve(sets));
    std::shuffle(sets.begin(), sets.end(), rng);
    sets.push_back(sets.front());  // seen twice (both compare panes)
    second.color(sets[3]);         // asking before resolving changes nothing
    second.resolve(sets);
    for (uint64_t k : sets) EXPECT_EQ(first.color(k), second.color(k)) << "set " << k;
    EXPECT_FALSE(first.resolve(sets)) << "the same sets again: nothing changes";
    EXPECT_EQ(first.onScreen(), 39);
  }
  palette::PoseSetColors none;
  EXPECT_EQ(none.color(palette::poseSetKey(1, 2)), palette::poseSetColor(palette::poseSetKey(1, 2)))
      << "a set not on screen has its own colour (eval's figures)";
}

TEST(Palette, SetsOnScreenAtOnceStayApart) {
  std::mt19937 rng(11);
  for (int n : {2, 8, 20, 39, palette::kPoseSetSlots}) {
    for (int trial = 0; trial < 40; ++trial) {
      const std::vector<uint64_t> sets = randomSets(rng, n, 57);
      palette::PoseSetColors p;
      p.resolve(sets);
      std::vector<palette::Color> shown;
      std::set<int> slots;
      for (uint64_t k : sets) shown.push_back(p.color(k)), slots.insert(p.slot(k));
      EXPECT_EQ(static_cast<int>(slots.size()), n) << "no two sets on screen share a colour";
      EXPECT_GE(minPairwise(shown, palette::perceptualDistance), 0.09) << n << " sets";
      if (n <= 8) {
        EXPECT_GE(minPairwise(shown, palette::perceptualDistance), palette::kClashDistance)
            << "few sets on screen: farther apart";
      }
      // Only clashing sets move: a set whose preferred colour is not near any other set's preferred colour keeps it.
      for (uint64_t k : sets) {
        bool near = false;
        for (uint64_t o : sets)
          near |= o != k && palette::perceptualDistance(palette::poseSetColor(k), palette::poseSetColor(o)) <
                                palette::kClashDistance;
        if (!near) {
          EXPECT_EQ(p.color(k), palette::poseSetColor(k));
        }
      }
    }
  }
  // More sets than slots: every slot is used, none more than twice.
  palette::PoseSetColors p;
  const std::vector<uint64_t> many = randomSets(rng, 2 * palette::kPoseSetSlots, 57);
  p.resolve(many);
  std::map<int, int> use;
  for (uint64_t k : many) ++use[p.slot(k)];
  EXPECT_EQ(static_cast<int>(use.size()), palette::kPoseSetSlots);
  for (auto [slot, n] : use) EXPECT_LE(n, 2) << "slot " << slot;
}

TEST(Palette, OutlinesContrastWithEveryColourTheyMaySitOn) {
  std::vector<palette::Color> under{palette::skinColor(), {0.16f, 0.17f, 0.20f}, {0.15f, 0.45f, 1.0f}};
  for (int s = 0; s < palette::kPoseSetSlots; ++s) under.push_back(palette::poseSetSlotColor(s));
  for (int k = 0; k <= 16; ++k)
    under.push_back(palette::viridis(k / 16.0f)), under.push_back(palette::errorRamp(k / 16.0f));
  for (const palette::Color& c : under) {
    const palette::Color o = palette::contrastOutline(c);
    EXPECT_GE(wcagContrast(o, c), 4.0) << c[0] << " " << c[1] << " " << c[2];
  }
  EXPECT_LT(palette::relativeLuminance(palette::contrastOutline({1, 1, 0.6f})), 0.1) << "dark on light";
  EXPECT_GT(palette::relativeLuminance(palette::contrastOutline({0.1f, 0.1f, 0.3f})), 0.8) << "light on dark";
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
  EXPECT_EQ(palette::errorRamp(3.0f), palette::errorRamp(1.0f));
  EXPECT_EQ(palette::errorRamp(std::nanf("")), palette::errorRamp(0.0f));
}

TEST(Palette, TheErrorRampReadsTheSameToRedGreenColourBlindViewers) {
  // Machado, Oliveira & Fernandes (2009) full-severity protanopia and deuteranopia, on linear RGB.
  const double kProtan[3][3] = {
      {0.152286, 1.052583, -0.204868}, {0.114503, 0.786281, 0.099216}, {-0.003882, -0.048116, 1.051998}};
  const double kDeutan[3][3] = {
      {0.367322, 0.860646, -0.227968}, {0.280085, 0.672501, 0.047413}, {-0.011820, 0.042940, 0.968881}};
  auto lin = [](double u) { return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); };
  auto enc = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u <= 0.0031308 ? 12.92 * u : 1.055 * std::pow(u, 1 / 2.4) - 0.055;
  };
  auto simulate = [&](const palette::Color& c, const double(*m)[3]) {
    const double r = lin(c[0]), g = lin(c[1]), b = lin(c[2]);
    palette::Color out;
    for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(enc(m[i][0] * r + m[i][1] * g + m[i][2] * b));
    return out;
  };
  for (const double(*m)[3] : {static_cast<const double(*)[3]>(nullptr), kProtan, kDeutan}) {
    double last = -1;
    for (int k = 0; k <= 16; ++k) {
      const palette::Color c = palette::errorRamp(k / 16.0f), seen = m ? simulate(c, m) : c;
      const double l = cieLab(seen)[0];
      EXPECT_GT(l, last + 2.0) << "lightness rises at every step, step " << k;
      last = l;
    }
    const palette::Color lo = palette::errorRamp(0), hi = palette::errorRamp(1);
    EXPECT_GT(deltaE76(m ? simulate(lo, m) : lo, m ? simulate(hi, m) : hi), 60.0);
  }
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
