// BpSolver against brute-force enumeration of the per-frame energy on small random problems: exact on chains and
// trees (with and without the temporal term, warm or cold, damped or not); on small loopy graphs the gap to the
// optimum is measured and reported. Also solveIndependent against a per-feature argmin, and cancellation.

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "core/util/error.h"
#include "support/bp_problems.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::Edges;
using test::Rng;

// The energy of method.md written out from pose sets (independent of LabelSet::distance and frameEnergy).
double explicitEnergy(int numPoses, const Edges& edges, const std::vector<float>& unary, const std::vector<int>& t,
                      const std::vector<int>& previous, double ks, double kt) {
  const auto pairs = test::enumeratePosePairs(numPoses);
  const size_t L = pairs.size();
  double e = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    e += unary[i * L + t[i]];
    if (!previous.empty()) e += kt * test::poseSetDistance(pairs[t[i]], pairs[previous[i]]);
  }
  for (const auto& [i, j] : edges) e += ks * test::poseSetDistance(pairs[t[i]], pairs[t[j]]);
  return e;
}

using test::bruteForce;
using test::chain;
using test::cycle;
using test::grid;
using test::Optimum;
using test::randomLabels;
using test::randomTree;
using test::randomUnary;
using test::star;

struct Problem {
  std::string shape;
  int P, F;
  Edges edges;
};

// Solves with BP and checks it reaches the brute-force optimum. Returns false (with a message) only for a near tie,
// where the optimum is not unique and the per-feature argmin of min-marginals may legitimately mix two optima.
void expectExactOnTree(const Problem& pr, Rng& rng, const BpOptions& options, bool withPrevious, int& checked,
                       int& ties) {
  LabelSet labels(pr.P);
  const int L = labels.size();
  FeatureGraph graph = graphFromEdges(pr.F, pr.edges);
  ASSERT_EQ(static_cast<int>(graph.edges.size()), pr.F - 1) << pr.shape;
  const std::vector<float> unary = randomUnary(rng, pr.F, L);
  const std::vector<int> previous = withPrevious ? randomLabels(rng, pr.F, L) : std::vector<int>{};
  const double ks = rng.uniform(0.05, 0.8), kt = withPrevious ? rng.uniform(0.05, 0.5) : 0.0;
  const Optimum opt = bruteForce(pr.P, pr.F, graph.edges, unary, previous, ks, kt);
  BpSolver bp(labels, graph, options);
  std::vector<int> t;
  bp.solveFrame(unary.data(), previous, ks, kt, t);
  ASSERT_EQ(static_cast<int>(t.size()), pr.F);
  for (int l : t) ASSERT_TRUE(l >= 0 && l < L);
  const double e = frameEnergy(labels, graph, unary.data(), t, previous, ks, kt).total();
  ASSERT_NEAR(e, explicitEnergy(pr.P, graph.edges, unary, t, previous, ks, kt), 1e-9);
  ++checked;
  if (opt.secondGap < 1e-4) {
    ++ties;  // two optima (up to float noise): any of them is fine, a mixture is not checked
    EXPECT_LE(e, opt.energy + 1e-3) << pr.shape;
    return;
  }
  EXPECT_NEAR(e, opt.energy, 1e-5) << pr.shape << " P " << pr.P << " F " << pr.F
                                   << (withPrevious ? " with" : " without") << " previous frame";
  EXPECT_EQ(t, opt.labels) << pr.shape;
}

std::vector<Problem> treeProblems(Rng& rng) {
  std::vector<Problem> out;
  for (int P = 3; P <= 5; ++P) {
    const int maxF = P == 3 ? 7 : (P == 4 ? 6 : 5);
    for (int F = 2; F <= maxF; ++F) {
      std::vector<int> order(F);
      std::iota(order.begin(), order.end(), 0);
      out.push_back({"chain", P, F, chain(F, order)});
      std::vector<int> reversed(order.rbegin(), order.rend());
      out.push_back({"reversed chain", P, F, chain(F, reversed)});
      std::vector<int> zigzag;  // 0, F-1, 1, F-2, ...: the worst order for index sweeps
      for (int a = 0, b = F - 1; a <= b; ++a, --b) {
        zigzag.push_back(a);
        if (a != b) zigzag.push_back(b);
      }
      out.push_back({"zigzag chain", P, F, chain(F, zigzag)});
      out.push_back({"star", P, F, star(F)});
      out.push_back({"random tree", P, F, randomTree(rng, F, false)});
      out.push_back({"shuffled random tree", P, F, randomTree(rng, F, true)});
    }
  }
  return out;
}

TEST(BpSolver, FrameEnergyMatchesExplicitEnergy) {
  Rng rng(1);
  for (int rep = 0; rep < 200; ++rep) {
    const int P = rng.integer(2, 8), F = rng.integer(1, 9);
    LabelSet labels(P);
    Edges edges = randomTree(rng, F, true);
    for (int k = 0; k < 3 && F > 2; ++k) edges.emplace_back(rng.integer(0, F - 1), rng.integer(0, F - 1));
    FeatureGraph g = graphFromEdges(F, edges);
    const std::vector<float> u = randomUnary(rng, F, labels.size());
    const std::vector<int> t = randomLabels(rng, F, labels.size());
    const std::vector<int> prev = rep % 2 ? randomLabels(rng, F, labels.size()) : std::vector<int>{};
    const double ks = rng.uniform(0, 2), kt = rng.uniform(0, 2);
    const EnergyTerms e = frameEnergy(labels, g, u.data(), t, prev, ks, kt);
    EXPECT_NEAR(e.total(), explicitEnergy(P, g.edges, u, t, prev, ks, kt), 1e-9);
    double un = 0;
    for (int i = 0; i < F; ++i) un += u[static_cast<size_t>(i) * labels.size() + t[i]];
    EXPECT_NEAR(e.unary, un, 1e-9);
    if (prev.empty()) {
      EXPECT_EQ(e.temporal, 0.0);
    }
  }
}

TEST(BpSolver, ExactOnChainsAndTrees) {
  Rng rng(2);
  int checked = 0, ties = 0;
  for (const Problem& pr : treeProblems(rng))
    for (bool withPrevious : {false, true})
      for (int rep = 0; rep < 4; ++rep) expectExactOnTree(pr, rng, BpOptions{}, withPrevious, checked, ties);
  std::printf("[ trees ] %d problems solved exactly (%d near-ties skipped)\n", checked, ties);
  RecordProperty("tree_problems", checked);
  RecordProperty("tree_near_ties", ties);
  EXPECT_LT(ties, checked / 20);
}

TEST(BpSolver, OneSweepIsExactOnIndexOrderedChains) {
  // bp_solver.h: a forward sweep in index order followed by a backward sweep. On a chain 0 - 1 - ... - F-1 the forward
  // sweep makes every left-to-right message final and the backward sweep every right-to-left one, so a single sweep
  // must already be exact. (On general trees or other numberings more sweeps are needed; the solver keeps sweeping
  // until messages stop changing, which ExactOnChainsAndTrees covers.)
  Rng rng(13);
  BpOptions o;
  o.maxSweeps = 1;
  int checked = 0, ties = 0;
  for (int P = 3; P <= 5; ++P)
    for (int F = 2; F <= (P == 5 ? 5 : 7); ++F) {
      std::vector<int> order(F);
      std::iota(order.begin(), order.end(), 0);
      const Problem pr{"index-ordered chain", P, F, chain(F, order)};
      for (int rep = 0; rep < 6; ++rep) expectExactOnTree(pr, rng, o, rep % 2 == 1, checked, ties);
    }
  EXPECT_LT(ties, checked / 10 + 1);
}

int treeDiameter(int F, const Edges& edges) {
  const FeatureGraph g = graphFromEdges(F, edges);
  int best = 0;
  for (int s = 0; s < F; ++s) {
    std::vector<int> d(F, -1), queue = {s};
    d[s] = 0;
    for (size_t q = 0; q < queue.size(); ++q)
      for (int n : g.neighbours[queue[q]])
        if (d[n] < 0) d[n] = d[queue[q]] + 1, queue.push_back(n);
    best = std::max(best, *std::max_element(d.begin(), d.end()));
  }
  return best;
}

TEST(BpSolver, TreesNeedAtMostHalfTheirDiameterInSweeps) {
  // Each half-sweep makes at least one more level of messages final, so ceil(diameter / 2) forward+backward sweeps
  // are exact on any tree in any numbering (bp_solver.h).
  Rng rng(14);
  int checked = 0, ties = 0;
  for (int P = 3; P <= 5; ++P)
    for (int F = 3; F <= (P == 5 ? 5 : 7); ++F)
      for (int rep = 0; rep < 8; ++rep) {
        const Edges edges = rep % 4 == 0 ? [&] {
          std::vector<int> zigzag;
          for (int a = 0, b = F - 1; a <= b; ++a, --b) {
            zigzag.push_back(a);
            if (a != b) zigzag.push_back(b);
          }
          return chain(F, zigzag);
        }()
                                         : randomTree(rng, F, true);
        BpOptions o;
        o.maxSweeps = (treeDiameter(F, edges) + 1) / 2;
        expectExactOnTree({"tree", P, F, edges}, rng, o, rep % 2 == 1, checked, ties);
      }
  EXPECT_LT(ties, checked / 10 + 1);
}

TEST(BpSolver, ExactOnTreesWithTextbookMessages) {
  Rng rng(3);
  BpOptions o;
  o.fastMessages = false;
  int checked = 0, ties = 0;
  for (const Problem& pr : treeProblems(rng)) expectExactOnTree(pr, rng, o, true, checked, ties);
  EXPECT_LT(ties, checked / 10 + 1);
}

TEST(BpSolver, DampingIsStillExactOnTrees) {
  Rng rng(4);
  BpOptions o;
  o.damping = 0.5;
  o.maxSweeps = 400;
  o.tolerance = 1e-7;
  int checked = 0, ties = 0;
  for (const Problem& pr : treeProblems(rng))
    for (bool withPrevious : {false, true}) expectExactOnTree(pr, rng, o, withPrevious, checked, ties);
  EXPECT_LT(ties, checked / 10 + 1);
}

TEST(BpSolver, WarmStartReachesTheColdStartLabelsOnTrees) {
  // A solver that carries messages from an earlier, unrelated frame (and another k_s) must end where a fresh one does.
  Rng rng(5);
  int compared = 0;
  for (const Problem& pr : treeProblems(rng)) {
    LabelSet labels(pr.P);
    const int L = labels.size();
    FeatureGraph graph = graphFromEdges(pr.F, pr.edges);
    BpOptions warmOptions;
    warmOptions.warmStart = true;
    BpOptions coldOptions;
    coldOptions.warmStart = false;
    BpSolver warm(labels, graph, warmOptions);
    std::vector<int> t0, tw, tc;
    const std::vector<float> u0 = randomUnary(rng, pr.F, L);
    warm.solveFrame(u0.data(), {}, rng.uniform(0.5, 2.0), 0.0, t0);
    const std::vector<float> u1 = randomUnary(rng, pr.F, L);
    const double ks = rng.uniform(0.05, 0.5), kt = rng.uniform(0.0, 0.3);
    warm.solveFrame(u1.data(), t0, ks, kt, tw);
    BpSolver cold(labels, graph, coldOptions);
    cold.solveFrame(u1.data(), t0, ks, kt, tc);
    const Optimum opt = bruteForce(pr.P, pr.F, graph.edges, u1, t0, ks, kt);
    if (opt.secondGap < 1e-4) continue;
    EXPECT_EQ(tw, tc) << pr.shape << " P " << pr.P << " F " << pr.F;
    EXPECT_EQ(tc, opt.labels) << pr.shape;
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(BpSolver, LoopyGraphsReportTheGap) {
  Rng rng(6);
  struct Loopy {
    std::string name;
    int P, F;
    Edges edges;
  };
  const std::vector<Loopy> shapes = {
      {"cycle4", 5, 4, cycle(4)},    {"cycle5", 4, 5, cycle(5)},
      {"cycle6", 4, 6, cycle(6)},    {"cycle7", 3, 7, cycle(7)},
      {"grid2x3", 4, 6, grid(2, 3)}, {"grid3x3", 3, 9, grid(3, 3)},
      {"grid2x4", 3, 8, grid(2, 4)}, {"K4", 4, 4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}},
  };
  for (const Loopy& s : shapes) {
    LabelSet labels(s.P);
    const int L = labels.size();
    FeatureGraph graph = graphFromEdges(s.F, s.edges);
    int optimal = 0, runs = 0;
    double worst = 0, total = 0;
    for (int rep = 0; rep < 25; ++rep) {
      const std::vector<float> u = randomUnary(rng, s.F, L);
      const bool withPrevious = rep % 2 == 1;
      const std::vector<int> prev = withPrevious ? randomLabels(rng, s.F, L) : std::vector<int>{};
      // Strong coupling makes loops matter.
      const double ks = rng.uniform(0.2, 1.0), kt = withPrevious ? rng.uniform(0.05, 0.3) : 0.0;
      BpSolver bp(labels, graph);
      std::vector<int> t;
      bp.solveFrame(u.data(), prev, ks, kt, t);
      ASSERT_EQ(static_cast<int>(t.size()), s.F);
      for (int l : t) ASSERT_TRUE(l >= 0 && l < L) << s.name;
      const double e = frameEnergy(labels, graph, u.data(), t, prev, ks, kt).total();
      const Optimum opt = bruteForce(s.P, s.F, graph.edges, u, prev, ks, kt);
      ASSERT_GE(e, opt.energy - 1e-6) << s.name << ": BP below the brute-force minimum";
      const double gap = e - opt.energy;
      worst = std::max(worst, gap);
      total += gap;
      optimal += gap < 1e-6;
      ++runs;
    }
    std::printf("[ loopy %-8s ] P %d L %2d F %d: optimal in %d/%d runs, mean gap %.4g, worst gap %.4g\n",
                s.name.c_str(), s.P, L, s.F, optimal, runs, total / runs, worst);
    RecordProperty(s.name + "_optimal_runs", optimal);
    RecordProperty(s.name + "_worst_gap", std::to_string(worst));
    RecordProperty(s.name + "_mean_gap", std::to_string(total / runs));
  }
}

TEST(BpSolver, SolveIndependentIsThePerFeatureArgmin) {
  Rng rng(8);
  for (int rep = 0; rep < 200; ++rep) {
    const int F = rng.integer(1, 30), L = rng.integer(1, 60);
    std::vector<float> u(static_cast<size_t>(F) * L);
    for (float& x : u) x = static_cast<float>(rng.integer(0, 5));  // ties: the lowest label must win
    std::vector<int> t;
    solveIndependent(u.data(), F, L, t);
    ASSERT_EQ(static_cast<int>(t.size()), F);
    for (int i = 0; i < F; ++i) {
      int best = 0;
      for (int l = 1; l < L; ++l)
        if (u[static_cast<size_t>(i) * L + l] < u[static_cast<size_t>(i) * L + best]) best = l;
      EXPECT_EQ(t[i], best);
    }
  }
}

TEST(BpSolver, WithoutCouplingEqualsIndependent) {
  Rng rng(9);
  for (int rep = 0; rep < 50; ++rep) {
    const int P = rng.integer(2, 12), F = rng.integer(2, 20);
    LabelSet labels(P);
    const int L = labels.size();
    Edges edges = randomTree(rng, F, true);
    for (int k = 0; k < F; ++k) edges.emplace_back(rng.integer(0, F - 1), rng.integer(0, F - 1));
    FeatureGraph graph = graphFromEdges(F, edges);
    BpSolver bp(labels, graph);
    // Leave stale messages from a coupled solve behind first: they must not leak into the uncoupled one.
    std::vector<int> t, ind;
    const std::vector<float> u0 = randomUnary(rng, F, L);
    bp.solveFrame(u0.data(), {}, 0.7, 0.0, t);
    const std::vector<float> u = randomUnary(rng, F, L);
    bp.solveFrame(u.data(), randomLabels(rng, F, L), 0.0, 0.0, t);
    solveIndependent(u.data(), F, L, ind);
    EXPECT_EQ(t, ind);
    // k_s = 0 but k_t > 0: each feature alone minimises R + k_t S(., t').
    const std::vector<int> prev = randomLabels(rng, F, L);
    const double kt = rng.uniform(0.0, 0.5);
    bp.solveFrame(u.data(), prev, 0.0, kt, t);
    const auto pairs = test::enumeratePosePairs(P);
    for (int i = 0; i < F; ++i) {
      int best = 0;
      double bestE = INFINITY;
      for (int l = 0; l < L; ++l) {
        const double e = u[static_cast<size_t>(i) * L + l] + kt * test::poseSetDistance(pairs[l], pairs[prev[i]]);
        if (e < bestE - 1e-7) bestE = e, best = l;
      }
      EXPECT_EQ(t[i], best);
    }
  }
}

class StopAfter : public SolveVisitor {
 public:
  explicit StopAfter(int sweeps) : left_(sweeps) {}
  bool sweep(int, int, double) override {
    ++calls;
    return --left_ > 0;
  }
  int calls = 0;

 private:
  int left_;
};

TEST(BpSolver, VisitorReturningFalseThrowsCancelled) {
  Rng rng(10);
  const int P = 6, F = 12;
  LabelSet labels(P);
  FeatureGraph graph = graphFromEdges(F, grid(3, 4));
  const std::vector<float> u = randomUnary(rng, F, labels.size());
  BpOptions o;
  o.maxSweeps = 50;
  o.tolerance = 0.0;  // never converges early
  BpSolver bp(labels, graph, o);
  std::vector<int> t;
  StopAfter stopFirst(1);
  EXPECT_THROW(bp.solveFrame(u.data(), {}, 0.3, 0.0, t, &stopFirst), Cancelled);
  EXPECT_EQ(stopFirst.calls, 1);
  StopAfter stopThird(3);
  EXPECT_THROW(bp.solveFrame(u.data(), {}, 0.3, 0.0, t, &stopThird), Cancelled);
  EXPECT_EQ(stopThird.calls, 3);
  // A visitor that never says stop sees every sweep and no exception.
  StopAfter never(1000);
  BpFrameStats stats;
  EXPECT_NO_THROW(stats = bp.solveFrame(u.data(), {}, 0.3, 0.0, t, &never));
  EXPECT_EQ(never.calls, 50);
  EXPECT_EQ(stats.sweeps, 50);
}

TEST(BpSolver, BeliefsAreMinMarginalsOnTrees) {
  // On a tree, b_i(t) - min b_i equals the brute-force min-marginal of (i, t) minus the optimum.
  Rng rng(12);
  const int P = 4, F = 5;
  LabelSet labels(P);
  const int L = labels.size();
  for (int rep = 0; rep < 10; ++rep) {
    const Edges edges = randomTree(rng, F, true);
    FeatureGraph graph = graphFromEdges(F, edges);
    const std::vector<float> u = randomUnary(rng, F, L);
    const double ks = rng.uniform(0.1, 0.6);
    BpSolver bp(labels, graph);
    std::vector<int> t;
    bp.solveFrame(u.data(), {}, ks, 0.0, t);
    const Optimum opt = bruteForce(P, F, graph.edges, u, {}, ks, 0.0);
    for (int i = 0; i < F; ++i) {
      std::vector<float> b(L);
      bp.beliefs(i, b.data());
      const float bmin = *std::min_element(b.begin(), b.end());
      for (int l = 0; l < L; ++l) {
        std::vector<float> clamped = u;  // forbid every other label of feature i
        for (int k = 0; k < L; ++k)
          if (k != l) clamped[static_cast<size_t>(i) * L + k] = 1e6f;
        const double minMarginal = bruteForce(P, F, graph.edges, clamped, {}, ks, 0.0).energy;
        EXPECT_NEAR(b[l] - bmin, minMarginal - opt.energy, 1e-4) << "feature " << i << " label " << l;
      }
    }
  }
}

}  // namespace
}  // namespace blendmap::core
