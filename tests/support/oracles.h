#pragma once
// Independent reference implementations ("oracles") shared by the engine's test suites. Nothing here calls the code
// under test: each oracle is the slow, obvious computation the fast library code must agree with.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace blendmap::test {

/// Deterministic random numbers with an explicit mapping (no reliance on std distributions' algorithms).
class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return (gen_() >> 5) * (1.0 / 134217728.0); }  // 27 random bits
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }
  /// Standard normal (Box-Muller).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  uint32_t raw() { return gen_(); }

 private:
  std::mt19937 gen_;
};

/// Which weights a pose pair may take, mirrored from the method (kept separate from the library's enum on purpose).
enum class Region { Simplex, Box };

/// f(wa, wb) = |rho - wa d_a - wb d_b|^2 evaluated directly from the vectors, in long double.
inline long double directObjective(const std::vector<double>& rho, const std::vector<double>& da,
                                   const std::vector<double>& db, long double wa, long double wb) {
  long double s = 0;
  for (size_t k = 0; k < rho.size(); ++k) {
    const long double r = rho[k] - wa * da[k] - wb * db[k];
    s += r * r;
  }
  return s;
}

/// Minimum of a 2-variable convex quadratic over the Simplex (wa, wb >= 0, wa + wb <= 1) or the Box ([0,1]^2), by a
/// plain grid over the whole region followed by a zooming grid search around the best point (candidates are
/// projected into the region, so boundary points are always sampled). `f` is any callable (wa, wb) -> value.
struct GridMinimum {
  long double coarse;   ///< best value on the initial grid
  long double refined;  ///< best value after the zoom
  double wa, wb;        ///< where `refined` was found
  double spacing;       ///< spacing of the initial grid
};

inline void projectInto(Region region, double& wa, double& wb) {
  wa = std::clamp(wa, 0.0, 1.0);
  wb = std::clamp(wb, 0.0, 1.0);
  if (region == Region::Simplex && wa + wb > 1.0) {
    // Euclidean projection onto the edge wa + wb = 1 (then clamp to its ends).
    const double shift = 0.5 * (wa + wb - 1.0);
    wa -= shift;
    wb -= shift;
    if (wa < 0) wb = 1.0, wa = 0.0;
    if (wb < 0) wa = 1.0, wb = 0.0;
  }
}

template <typename F>
GridMinimum gridMinimise(Region region, F&& f, int n = 48) {
  GridMinimum g{std::numeric_limits<long double>::infinity(), 0, 0, 0, 1.0 / n};
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      if (region == Region::Simplex && i + j > n) continue;
      const double wa = static_cast<double>(i) / n, wb = static_cast<double>(j) / n;
      const long double v = f(wa, wb);
      if (v < g.coarse) g.coarse = v, g.wa = wa, g.wb = wb;
    }
  g.refined = g.coarse;
  // Zoom: a 9x9 grid of half-width r around the best point. If the best lies on the window's rim the minimum may be
  // outside it (a long narrow valley), so recentre without shrinking; otherwise shrink.
  double r = 2.0 / n;
  for (int iter = 0; iter < 4000 && r > 1e-15; ++iter) {
    const int m = 4;
    double bestA = g.wa, bestB = g.wb;
    long double best = g.refined;
    bool rim = false;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j) {
        double wa = g.wa + r * i / m, wb = g.wb + r * j / m;
        projectInto(region, wa, wb);
        const long double v = f(wa, wb);
        if (v < best) best = v, bestA = wa, bestB = wb, rim = std::abs(i) == m || std::abs(j) == m;
      }
    const bool moved = best < g.refined;
    g.refined = best, g.wa = bestA, g.wb = bestB;
    if (!(moved && rim)) r *= 0.35;
  }
  return g;
}

/// gridMinimise for the quadratic f = c - 2 (wa ba + wb bb) + [wa wb] G [wa wb]^T, followed by a pattern search whose
/// directions include the eigenvectors of G, so a long narrow valley (nearly parallel d_a, d_b) is followed to its end
/// instead of stalling; the step grows after a success and shrinks after a failure.
template <typename F>
GridMinimum gridMinimiseQuadratic(Region region, F&& f, long double gaa, long double gab, long double gbb, int n = 48) {
  GridMinimum g = gridMinimise(region, f, n);
  // Eigenvectors of the symmetric 2x2 G.
  const long double theta = 0.5L * std::atan2(2 * gab, gaa - gbb);
  const double c = static_cast<double>(std::cos(theta)), s = static_cast<double>(std::sin(theta));
  const double dirs[][2] = {{1, 0}, {0, 1}, {1, -1}, {1, 1}, {c, s}, {-s, c}};
  double h = 1.0 / n;
  for (int iter = 0; iter < 200000 && h > 1e-17; ++iter) {
    bool improved = false;
    for (const auto& d : dirs)
      for (double sign : {1.0, -1.0}) {
        double wa = g.wa + sign * h * d[0], wb = g.wb + sign * h * d[1];
        projectInto(region, wa, wb);
        const long double v = f(wa, wb);
        if (v < g.refined) {
          g.refined = v, g.wa = wa, g.wb = wb;
          improved = true;
        }
      }
    h = improved ? std::min(2.0 * h, 1.0) : 0.5 * h;
  }
  return g;
}

/// Pose pairs (a < b) over P poses in the order the method numbers labels: a-major.
inline std::vector<std::pair<int, int>> enumeratePosePairs(int numPoses) {
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < numPoses; ++a)
    for (int b = a + 1; b < numPoses; ++b) out.emplace_back(a, b);
  return out;
}

/// Hamming distance between two pose sets {a, b} and {c, d} (neutral implicit), by counting shared members.
inline int poseSetDistance(std::pair<int, int> s, std::pair<int, int> t) {
  int shared = 0;
  for (int x : {s.first, s.second})
    if (x == t.first || x == t.second) ++shared;
  return 2 - shared;
}

}  // namespace blendmap::test
