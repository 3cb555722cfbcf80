// Pose sets of up to four poses: the exact set QP against the pair QP and a dense grid, the generalised fast BP
// message against the textbook message, and set BP against brute force on a small tree.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "core/math/bounded_qp.h"
#include "core/math/pose_pair_qp.h"
#include "core/math/pose_set_qp.h"
#include "core/metrics/pose_set_metrics.h"
#include "core/solve/set_bp.h"

using namespace blendmap::core;

namespace {

struct Lcg {
  explicit Lcg(uint64_t s) : state(s * 2862933555777941757ull + 3037000493ull) {}
  double uniform() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  }
  double normal() {
    double u = uniform();
    while (u <= 0) u = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * uniform());
  }
  int integer(int n) { return static_cast<int>(uniform() * n) % n; }
  uint64_t state;
};

// G = D^T D, b = D^T rho, c = |rho|^2 for random D (m by k) and rho.
void randomProblem(Lcg& rng, int k, int m, std::vector<double>& G, std::vector<double>& b, double& c) {
  std::vector<double> D(m * k), rho(m);
  for (auto& x : D) x = rng.normal();
  for (auto& x : rho) x = 1.5 * rng.normal();
  if (rng.uniform() < 0.2 && k >= 2)  // nearly parallel columns now and then
    for (int r = 0; r < m; ++r) D[r * k + 1] = D[r * k] * 1.0000001;
  G.assign(k * k, 0.0);
  b.assign(k, 0.0);
  c = 0.0;
  for (int r = 0; r < m; ++r) {
    c += rho[r] * rho[r];
    for (int q = 0; q < k; ++q) {
      b[q] += D[r * k + q] * rho[r];
      for (int s = 0; s < k; ++s) G[q * k + s] += D[r * k + q] * D[r * k + s];
    }
  }
}

double evalF(int k, const std::vector<double>& G, const std::vector<double>& b, double c, const double* w) {
  double f = c;
  for (int q = 0; q < k; ++q) {
    f -= 2 * b[q] * w[q];
    for (int s = 0; s < k; ++s) f += w[q] * G[q * k + s] * w[s];
  }
  return f;
}

TEST(PoseSetQp, PairsAgreeWithThePairQp) {
  Lcg rng(1);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> G, b;
    double c;
    randomProblem(rng, 2, 6, G, b, c);
    for (WeightDomain d : {WeightDomain::Simplex, WeightDomain::Box}) {
      const SetFit s = fitPoseSet(2, G.data(), b.data(), c, d);
      const PairFit<double> p = fitPosePair<double>(G[0], G[1], G[3], b[0], b[1], c, d);
      EXPECT_NEAR(s.cost, p.cost, 1e-7 * (1 + c)) << trial;
    }
  }
}

TEST(PoseSetQp, NoGridPointBeatsTheSolution) {
  Lcg rng(2);
  for (int trial = 0; trial < 120; ++trial) {
    const int k = 3 + trial % 2;
    std::vector<double> G, b;
    double c;
    randomProblem(rng, k, 7, G, b, c);
    for (WeightDomain d : {WeightDomain::Simplex, WeightDomain::Box}) {
      const SetFit s = fitPoseSet(k, G.data(), b.data(), c, d);
      double sum = 0;
      for (int q = 0; q < k; ++q) {
        EXPECT_GE(s.w[q], 0.0);
        EXPECT_LE(s.w[q], 1.0);
        sum += s.w[q];
      }
      if (d == WeightDomain::Simplex) {
        EXPECT_LE(sum, 1.0 + 1e-9);
      }
      EXPECT_NEAR(s.cost, std::max(0.0, evalF(k, G, b, c, s.w)), 1e-9 * (1 + c));
      const int n = 10;
      double w[4];
      std::function<void(int)> rec = [&](int q) {
        if (q == k) {
          double t = 0;
          for (int r = 0; r < k; ++r) t += w[r];
          if (d == WeightDomain::Simplex && t > 1.0 + 1e-12) return;
          EXPECT_GE(evalF(k, G, b, c, w), s.cost - 1e-8 * (1 + c)) << trial;
          return;
        }
        for (int i = 0; i <= n; ++i) w[q] = static_cast<double>(i) / n, rec(q + 1);
      };
      rec(0);
    }
  }
}

TEST(PoseSetQp, LargerBoxSetsAgreeWithTheActiveSetSolver) {
  Lcg rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const int k = 4 + trial % 3;  // 4, 5, 6
    std::vector<double> G, b;
    double c;
    randomProblem(rng, k, 9, G, b, c);
    const SetFit s = fitPoseSet(k, G.data(), b.data(), c, WeightDomain::Box);
    Eigen::MatrixXd H(k, k);
    Eigen::VectorXd g(k), w;
    for (int q = 0; q < k; ++q) {
      g[q] = 2 * b[q];
      for (int r = 0; r < k; ++r) H(q, r) = 2 * G[q * k + r];
    }
    solveBoundedQp(H, g, Eigen::VectorXd::Zero(k), Eigen::VectorXd::Ones(k), w);
    EXPECT_NEAR(s.cost, std::max(0.0, evalF(k, G, b, c, w.data())), 1e-6 * (1 + c)) << trial;
  }
}

uint64_t randomSet(Lcg& rng, int k, int P) {
  uint64_t m = 0;
  while (__builtin_popcountll(m) < k) m |= uint64_t(1) << rng.integer(P);
  return m;
}

TEST(SetBp, FastMessageEqualsTextbookMessage) {
  Lcg rng(3);
  SubsetTable table;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 3, P = 6 + trial % 20;
    const int nFrom = 1 + rng.integer(60), nTo = 1 + rng.integer(60);
    std::vector<uint64_t> from(nFrom), to(nTo);
    for (auto& m : from) m = randomSet(rng, k, P);
    for (auto& m : to) m = rng.uniform() < 0.3 ? from[rng.integer(nFrom)] : randomSet(rng, k, P);
    std::vector<float> h(nFrom), m1(nTo), m2(nTo);
    for (auto& x : h) x = static_cast<float>(3 * rng.uniform());
    const float ks = static_cast<float>(0.05 + rng.uniform());
    const float a = fastSetMessage(k, from.data(), h.data(), nFrom, to.data(), nTo, ks, m1.data(), table);
    const float bmin = naiveSetMessage(k, from.data(), h.data(), nFrom, to.data(), nTo, ks, m2.data());
    EXPECT_NEAR(a, bmin, 1e-5);
    for (int q = 0; q < nTo; ++q) EXPECT_NEAR(m1[q], m2[q], 1e-5) << trial << " " << q;
  }
}

TEST(SetBp, ExactOnATreeAgainstBruteForce) {
  Lcg rng(4);
  // A path of four features (a tree): BP after one forward+backward sweep is exact.
  FeatureGraph g;
  g.neighbours = {{1}, {0, 2}, {1, 3}, {2}};
  g.edges = {{0, 1}, {1, 2}, {2, 3}};
  for (int trial = 0; trial < 30; ++trial) {
    const int k = 3, P = 7;
    SetLabelSpace space;
    space.k = k;
    std::vector<float> unary;
    for (int i = 0; i < 4; ++i) {
      const int K = 3 + rng.integer(4);
      for (int q = 0; q < K; ++q) {
        uint64_t m;
        bool dup;
        do {
          m = randomSet(rng, k, P);
          dup = false;
          for (int r = space.offsets.back(); r < static_cast<int>(space.masks.size()); ++r) dup |= space.masks[r] == m;
        } while (dup);
        space.masks.push_back(m);
        unary.push_back(static_cast<float>(2 * rng.uniform()));
      }
      space.offsets.push_back(static_cast<int>(space.masks.size()));
    }
    std::vector<uint64_t> previous(4);
    for (auto& m : previous) m = randomSet(rng, k, P);
    const double ks = 0.3, kt = 0.2;
    BpOptions o;
    o.maxSweeps = 3;
    SetBpSolver bp(g, o);
    std::vector<int> chosen;
    bp.solveFrame(space, unary.data(), previous, ks, kt, chosen);
    const double e = setFrameEnergy(space, g, unary.data(), chosen, previous, ks, kt);
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> t(4);
    for (t[0] = 0; t[0] < space.size(0); ++t[0])
      for (t[1] = 0; t[1] < space.size(1); ++t[1])
        for (t[2] = 0; t[2] < space.size(2); ++t[2])
          for (t[3] = 0; t[3] < space.size(3); ++t[3])
            best = std::min(best, setFrameEnergy(space, g, unary.data(), t, previous, ks, kt));
    EXPECT_NEAR(e, best, 1e-5) << trial;
  }
}

TEST(PoseSetMetrics, CountFlipsDisagreementAndPoses) {
  FeatureGraph g;
  g.neighbours = {{1}, {0}};
  g.edges = {{0, 1}};
  TakeMetrics m;
  poseSetMetrics({{0b0111, 0b0111}, {0b0111, 0b1011}, {0b0111, 0b1011}}, g, m);
  EXPECT_DOUBLE_EQ(m.labelFlips, 1.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.edgeDiscontinuity, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.posesPerFrame, (3.0 + 4.0 + 4.0) / 3.0);
}

}  // namespace
