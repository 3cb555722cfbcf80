#pragma once
// The closed-form 2-variable QP behind every unary cost (method.md, "Labels and the retargeting error").
//
//   minimise  f(wa, wb) = c - 2 (wa ba + wb bb) + wa^2 Gaa + 2 wa wb Gab + wb^2 Gbb  =  |rho - wa d_a - wb d_b|^2
//   over      Simplex: wa, wb >= 0, wa + wb <= 1   (the paper's convex combination with the neutral), or
//             Box:     0 <= wa, wb <= 1            (each weight bounded on its own; a variant we evaluate).
//
// f is convex, so if the unconstrained stationary point is feasible it is the minimum; otherwise the minimum lies on
// the boundary, and each edge is a 1-D quadratic minimised by clamping (which also covers the corners).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/util/enum_names.h"

namespace blendmap::core {

enum class WeightDomain {
  Simplex,  ///< wa, wb >= 0 and wa + wb <= 1 (convex combination with the neutral; the paper)
  Box,      ///< 0 <= wa <= 1 and 0 <= wb <= 1 independently
};

/// The names of WeightDomain (--weights, presets).
inline constexpr EnumNames<WeightDomain, 2> kWeightDomainNames{"weight domain",
                                                               {{
                                                                   {WeightDomain::Simplex, "simplex"},
                                                                   {WeightDomain::Box, "box"},
                                                               }}};

template <typename T>
struct PairFit {
  T cost;  ///< the minimum of f, clamped at 0 against rounding
  T wa, wb;
};

template <typename T>
inline T pairObjective(T gaa, T gab, T gbb, T ba, T bb, T c, T wa, T wb) {
  return c - T(2) * (wa * ba + wb * bb) + wa * wa * gaa + T(2) * wa * wb * gab + wb * wb * gbb;
}

template <typename T>
inline PairFit<T> fitPosePair(T gaa, T gab, T gbb, T ba, T bb, T c, WeightDomain domain = WeightDomain::Simplex) {
  // Scale-free thresholds (no absolute constant: a rig in metres and one in micrometres behave alike).
  const T tiny = T(1e-12) * (gaa + gbb);
  const T det = gaa * gbb - gab * gab;
  // A Gram rounded to T knows det only to about eps * Gaa * Gbb. Below a safe multiple of that, d_a and d_b are
  // numerically parallel: the stationary point is rounding noise (yet may look feasible), and since the minimisers
  // then form a line that meets the boundary, a boundary point is optimal.
  const T kappa = std::max(T(1e-12), T(64) * std::numeric_limits<T>::epsilon());
  if (det > kappa * gaa * gbb) {
    const T wa = (gbb * ba - gab * bb) / det;
    const T wb = (gaa * bb - gab * ba) / det;
    const bool feasible = domain == WeightDomain::Simplex ? (wa >= T(0) && wb >= T(0) && wa + wb <= T(1))
                                                          : (wa >= T(0) && wb >= T(0) && wa <= T(1) && wb <= T(1));
    if (feasible) return {std::max(T(0), pairObjective(gaa, gab, gbb, ba, bb, c, wa, wb)), wa, wb};
  }
  auto clamp01 = [](T x) { return std::min(T(1), std::max(T(0), x)); };
  PairFit<T> best{std::numeric_limits<T>::max(), T(0), T(0)};
  auto consider = [&](T wa, T wb) {
    T f = pairObjective(gaa, gab, gbb, ba, bb, c, wa, wb);
    if (f < best.cost) best = {f, wa, wb};
  };
  // Edge wb = 0 and edge wa = 0 (both domains).
  consider(gaa > tiny ? clamp01(ba / gaa) : T(0), T(0));
  consider(T(0), gbb > tiny ? clamp01(bb / gbb) : T(0));
  if (domain == WeightDomain::Simplex) {
    // Edge wa + wb = 1, wa = s: f'(s) = 0 at s = (ba - bb + Gbb - Gab) / (Gaa - 2 Gab + Gbb).
    const T q = gaa - T(2) * gab + gbb;
    if (q > tiny) {
      const T s = clamp01((ba - bb + gbb - gab) / q);
      consider(s, T(1) - s);
    } else {  // d_a == d_b: f is linear along the edge, so an end is optimal
      consider(T(1), T(0));
      consider(T(0), T(1));
    }
  } else {
    // Edges wa = 1 and wb = 1.
    consider(T(1), gbb > tiny ? clamp01((bb - gab) / gbb) : T(0));
    consider(gaa > tiny ? clamp01((ba - gab) / gaa) : T(0), T(1));
  }
  best.cost = std::max(T(0), best.cost);
  return best;
}

}  // namespace blendmap::core
