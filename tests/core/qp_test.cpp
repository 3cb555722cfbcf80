// fitPosePair (the closed-form 2-variable QP behind every unary) against an independent oracle: a grid search over
// the feasible region followed by a zooming refinement, on thousands of random patches including the degenerate ones
// (d_a = 0, d_a parallel to d_b, d_a == d_b, rho = 0, exactly reachable rho, huge and tiny scales).

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/math/pose_pair_qp.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::GridMinimum;
using test::Region;
using test::Rng;

enum Kind {
  kGeneric,
  kZeroA,
  kZeroB,
  kBothZero,
  kParallel,
  kEqual,
  kZeroRho,
  kReachable,
  kNearlyParallel,
  kSingleMarker,
  kNumKinds
};

const char* kindName(int k) {
  static const char* names[] = {"generic",  "d_a=0", "d_b=0",     "d_a=d_b=0",       "parallel",
                                "d_a==d_b", "rho=0", "reachable", "nearly-parallel", "one marker"};
  return names[k];
}

struct Patch {
  std::vector<double> rho, da, db;
};

Patch randomPatch(Rng& rng, int kind) {
  const int markers = kind == kSingleMarker ? 1 : rng.integer(1, 8);
  const size_t m = static_cast<size_t>(3 * markers);
  Patch p;
  p.rho.resize(m);
  p.da.resize(m);
  p.db.resize(m);
  for (size_t k = 0; k < m; ++k) p.da[k] = rng.normal(), p.db[k] = rng.normal(), p.rho[k] = rng.normal();
  const double lambda = rng.uniform(-2.0, 2.0);
  switch (kind) {
    case kZeroA:
      std::fill(p.da.begin(), p.da.end(), 0.0);
      break;
    case kZeroB:
      std::fill(p.db.begin(), p.db.end(), 0.0);
      break;
    case kBothZero:
      std::fill(p.da.begin(), p.da.end(), 0.0);
      std::fill(p.db.begin(), p.db.end(), 0.0);
      break;
    case kParallel:
      for (size_t k = 0; k < m; ++k) p.db[k] = lambda * p.da[k];
      break;
    case kEqual:
      p.db = p.da;
      break;
    case kZeroRho:
      std::fill(p.rho.begin(), p.rho.end(), 0.0);
      break;
    case kReachable: {
      double wa = rng.uniform(), wb = rng.uniform();
      if (wa + wb > 1) wa = 1 - wa, wb = 1 - wb;
      for (size_t k = 0; k < m; ++k) p.rho[k] = wa * p.da[k] + wb * p.db[k];
      break;
    }
    case kNearlyParallel:
      for (size_t k = 0; k < m; ++k) p.db[k] = lambda * p.da[k] + 1e-4 * rng.normal();
      break;
    default:
      break;
  }
  // Targets sometimes far outside the reachable set (optimum at a corner or edge), sometimes small (interior).
  const double rhoScale = std::pow(10.0, rng.uniform(-1.5, 1.5));
  for (double& r : p.rho) r *= rhoScale;
  return p;
}

struct Quadratic {
  long double gaa = 0, gab = 0, gbb = 0, ba = 0, bb = 0, c = 0;
  long double operator()(long double wa, long double wb) const {
    return c - 2 * (wa * ba + wb * bb) + wa * wa * gaa + 2 * wa * wb * gab + wb * wb * gbb;
  }
  /// Size of the terms of f: rounding errors of any evaluation are relative to this.
  long double scale() const {
    const long double s = std::sqrt(c) + std::sqrt(gaa) + std::sqrt(gbb);
    return s * s;
  }
};

Quadratic quadraticOf(const Patch& p) {
  Quadratic q;
  for (size_t k = 0; k < p.rho.size(); ++k) {
    q.gaa += static_cast<long double>(p.da[k]) * p.da[k];
    q.gab += static_cast<long double>(p.da[k]) * p.db[k];
    q.gbb += static_cast<long double>(p.db[k]) * p.db[k];
    q.ba += static_cast<long double>(p.rho[k]) * p.da[k];
    q.bb += static_cast<long double>(p.rho[k]) * p.db[k];
    q.c += static_cast<long double>(p.rho[k]) * p.rho[k];
  }
  return q;
}

void scalePatch(Patch& p, double s) {
  for (auto* v : {&p.rho, &p.da, &p.db})
    for (double& x : *v) x *= s;
}

struct Worst {
  double rel = 0;
  std::string where;
  void update(double r, const std::string& w) {
    if (r > rel) rel = r, where = w;
  }
};

// Runs `count` patches of every kind through fitPosePair<T> and checks them against the oracle. `relTol` bounds the
// disagreement relative to the size of f's terms (Quadratic::scale).
template <typename T>
void checkAgainstGrid(WeightDomain domain, uint32_t seed, int count, const std::vector<double>& scales, double relTol,
                      double feasTol) {
  const Region region = domain == WeightDomain::Simplex ? Region::Simplex : Region::Box;
  Rng rng(seed);
  Worst worstCost, worstDirect;
  int checked = 0;
  for (int n = 0; n < count; ++n) {
    for (int kind = 0; kind < kNumKinds; ++kind) {
      Patch p = randomPatch(rng, kind);
      const double s = scales[rng.integer(0, static_cast<int>(scales.size()) - 1)];
      scalePatch(p, s);
      const Quadratic exact = quadraticOf(p);
      // The inputs the library sees, rounded to T; the oracle minimises the same rounded quadratic.
      const T gaa = static_cast<T>(exact.gaa), gab = static_cast<T>(exact.gab), gbb = static_cast<T>(exact.gbb);
      const T ba = static_cast<T>(exact.ba), bb = static_cast<T>(exact.bb), c = static_cast<T>(exact.c);
      Quadratic q;
      q.gaa = gaa, q.gab = gab, q.gbb = gbb, q.ba = ba, q.bb = bb, q.c = c;
      const PairFit<T> fit = fitPosePair<T>(gaa, gab, gbb, ba, bb, c, domain);
      const GridMinimum grid = test::gridMinimiseQuadratic(region, q, q.gaa, q.gab, q.gbb);
      const long double scale = std::max<long double>(q.scale(), std::numeric_limits<T>::min());
      const long double tol = relTol * scale;
      const std::string where = std::string(kindName(kind)) + " #" + std::to_string(n) + " scale " + std::to_string(s) +
                                " dim " + std::to_string(p.rho.size());
      ++checked;

      // Weights feasible (up to a few ulps on the slanted edge).
      ASSERT_TRUE(std::isfinite(fit.wa) && std::isfinite(fit.wb)) << where;
      ASSERT_GE(fit.wa, T(0)) << where;
      ASSERT_GE(fit.wb, T(0)) << where;
      if (domain == WeightDomain::Simplex) {
        ASSERT_LE(fit.wa + fit.wb, T(1) + T(feasTol)) << where;
      } else {
        ASSERT_LE(fit.wa, T(1)) << where;
        ASSERT_LE(fit.wb, T(1)) << where;
      }
      // Cost is non-negative and is the objective at the returned weights (recomputed from the vectors).
      ASSERT_GE(fit.cost, T(0)) << where;
      const long double direct = test::directObjective(p.rho, p.da, p.db, fit.wa, fit.wb);
      const long double directTol = relTol * std::max<long double>(exact.scale(), std::numeric_limits<T>::min());
      ASSERT_NEAR(static_cast<double>(fit.cost), static_cast<double>(direct), static_cast<double>(directTol))
          << where << ": cost is not |rho - wa d_a - wb d_b|^2 at the returned weights (wa " << fit.wa << ", wb "
          << fit.wb << ")";
      worstDirect.update(static_cast<double>(std::fabs(fit.cost - direct) / directTol * relTol), where);
      // Never above the grid minimum (every grid point is feasible), and equal to the refined minimum.
      ASSERT_LE(static_cast<long double>(fit.cost), grid.coarse + tol)
          << where << ": the closed form is worse than a grid point";
      ASSERT_NEAR(static_cast<double>(fit.cost), static_cast<double>(grid.refined), static_cast<double>(tol))
          << where << ": refined grid minimum at (" << grid.wa << ", " << grid.wb << "), closed form at (" << fit.wa
          << ", " << fit.wb << ")";
      worstCost.update(static_cast<double>(std::fabs(fit.cost - grid.refined) / tol * relTol), where);
      // The coarse grid can be above the optimum by at most what its spacing allows: from the optimum w*, the nearest
      // grid point g is within h in each coordinate, so f(g) - f(w*) <= |grad f(w*)|_1 h + lambda_max(2G) h^2.
      const long double h = grid.spacing;
      const long double wa = fit.wa, wb = fit.wb;
      const long double ga = 2 * (wa * q.gaa + wb * q.gab - q.ba), gb = 2 * (wa * q.gab + wb * q.gbb - q.bb);
      const long double lmax = q.gaa + q.gbb + std::fabs(q.gaa - q.gbb) + 2 * std::fabs(q.gab);
      const long double slack = (std::fabs(ga) + std::fabs(gb)) * h + lmax * h * h;
      ASSERT_LE(grid.coarse - fit.cost, slack + tol) << where << ": the grid found nothing near the claimed optimum";
    }
  }
  std::printf(
      "[ %s %s ] %d patches; worst |cost - refined grid| = %.3g, worst |cost - direct| = %.3g of f's scale "
      "(%s / %s)\n",
      sizeof(T) == 4 ? "float" : "double", domain == WeightDomain::Simplex ? "simplex" : "box", checked, worstCost.rel,
      worstDirect.rel, worstCost.where.c_str(), worstDirect.where.c_str());
}

const std::vector<double> kDoubleScales = {1e-30, 1e-6, 1e-3, 1.0, 1.0, 1.0, 1e3, 1e6, 1e30};
const std::vector<double> kFloatScales = {1e-4, 1e-2, 1.0, 1.0, 1.0, 1e2, 1e4};

TEST(PosePairQp, SimplexMatchesGridDouble) {
  checkAgainstGrid<double>(WeightDomain::Simplex, 11, 300, kDoubleScales, 1e-11, 1e-12);
}
TEST(PosePairQp, BoxMatchesGridDouble) {
  checkAgainstGrid<double>(WeightDomain::Box, 12, 300, kDoubleScales, 1e-11, 1e-12);
}
// The engine evaluates every unary in float: the same guarantees must hold with float inputs.
TEST(PosePairQp, SimplexMatchesGridFloat) {
  checkAgainstGrid<float>(WeightDomain::Simplex, 13, 300, kFloatScales, 1e-5, 1e-6);
}
TEST(PosePairQp, BoxMatchesGridFloat) {
  checkAgainstGrid<float>(WeightDomain::Box, 14, 300, kFloatScales, 1e-5, 1e-6);
}

TEST(PosePairQp, ReachableTargetsGiveZeroCostAndTheirWeights) {
  // rho = wa d_a + wb d_b with feasible weights and independent d_a, d_b: the minimum is 0 and unique.
  Rng rng(21);
  for (WeightDomain domain : {WeightDomain::Simplex, WeightDomain::Box}) {
    for (int n = 0; n < 500; ++n) {
      Patch p = randomPatch(rng, kGeneric);
      double wa = rng.uniform(), wb = rng.uniform();
      if (domain == WeightDomain::Simplex && wa + wb > 1) wa = 1 - wa, wb = 1 - wb;
      for (size_t k = 0; k < p.rho.size(); ++k) p.rho[k] = wa * p.da[k] + wb * p.db[k];
      const Quadratic q = quadraticOf(p);
      const double cosine = static_cast<double>(q.gab / std::sqrt(q.gaa * q.gbb));
      if (p.rho.size() < 6 || std::fabs(cosine) > 0.95) continue;  // keep the pair well conditioned
      const PairFit<double> fit = fitPosePair<double>(q.gaa, q.gab, q.gbb, q.ba, q.bb, q.c, domain);
      EXPECT_NEAR(fit.cost, 0.0, 1e-10 * static_cast<double>(q.scale()));
      EXPECT_NEAR(fit.wa, wa, 1e-7) << n;
      EXPECT_NEAR(fit.wb, wb, 1e-7) << n;
    }
  }
}

TEST(PosePairQp, HandPickedCases) {
  // d_a = e_x, d_b = e_y in a single 3-vector: f = |rho - (wa, wb, 0)|^2, so the minimiser is the projection of
  // (rho_x, rho_y) onto the region and the cost is the squared distance plus rho_z^2.
  struct Case {
    double rx, ry, rz;
    WeightDomain domain;
    double wa, wb;
  };
  const Case cases[] = {
      {0.2, 0.3, 0.0, WeightDomain::Simplex, 0.2, 0.3},    // interior
      {0.9, 0.9, 0.0, WeightDomain::Simplex, 0.5, 0.5},    // beyond the slanted edge
      {2.0, -1.0, 0.0, WeightDomain::Simplex, 1.0, 0.0},   // beyond the corner (1, 0)
      {-1.0, -1.0, 1.0, WeightDomain::Simplex, 0.0, 0.0},  // beyond the neutral corner
      {0.5, -3.0, 0.0, WeightDomain::Simplex, 0.5, 0.0},   // below the edge wb = 0
      {0.9, 0.9, 0.0, WeightDomain::Box, 0.9, 0.9},        // interior of the box, outside the simplex
      {1.5, 0.4, 0.0, WeightDomain::Box, 1.0, 0.4},        // beyond the edge wa = 1
      {2.0, 2.0, 0.5, WeightDomain::Box, 1.0, 1.0},        // beyond the corner (1, 1)
  };
  for (const Case& k : cases) {
    const PairFit<double> f =
        fitPosePair<double>(1, 0, 1, k.rx, k.ry, k.rx * k.rx + k.ry * k.ry + k.rz * k.rz, k.domain);
    const double expected = (k.rx - k.wa) * (k.rx - k.wa) + (k.ry - k.wb) * (k.ry - k.wb) + k.rz * k.rz;
    EXPECT_NEAR(f.wa, k.wa, 1e-12) << k.rx << "," << k.ry;
    EXPECT_NEAR(f.wb, k.wb, 1e-12) << k.rx << "," << k.ry;
    EXPECT_NEAR(f.cost, expected, 1e-12) << k.rx << "," << k.ry;
  }
  // All-zero input: cost 0 at the neutral.
  const PairFit<double> z = fitPosePair<double>(0, 0, 0, 0, 0, 0);
  EXPECT_EQ(z.cost, 0.0);
  EXPECT_EQ(z.wa, 0.0);
  EXPECT_EQ(z.wb, 0.0);
}

TEST(PosePairQp, ObjectiveIsTheSquaredResidual) {
  // pairObjective (the Gram form) against |rho - wa d_a - wb d_b|^2 at random points, in and outside the region.
  Rng rng(31);
  for (int n = 0; n < 1000; ++n) {
    Patch p = randomPatch(rng, kGeneric);
    const Quadratic q = quadraticOf(p);
    const double wa = rng.uniform(-2, 2), wb = rng.uniform(-2, 2);
    const double v = pairObjective<double>(q.gaa, q.gab, q.gbb, q.ba, q.bb, q.c, wa, wb);
    EXPECT_NEAR(v, static_cast<double>(test::directObjective(p.rho, p.da, p.db, wa, wb)),
                1e-10 * static_cast<double>(q.scale()) * 25);
  }
}

}  // namespace
}  // namespace blendmap::core
