// The frame certificate (core/solve/tree_bound.h) against enumeration: the bound never exceeds the optimum (on
// cycles, grids and random graphs, with and without the temporal term), equals it on trees, and subgradient
// iterations only raise it; BP's energy then lies between the bound and above the optimum.

#include <gtest/gtest.h>

#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "core/solve/tree_bound.h"
#include "core/util/json.h"
#include "support/bp_problems.h"
#include "support/oracles.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

using test::Edges;
using test::Rng;

Edges randomGraph(Rng& rng, int F, int extra) {
  Edges e = test::randomTree(rng, F, true);
  for (int k = 0; k < extra; ++k) {
    const int a = rng.integer(0, F - 1), b = rng.integer(0, F - 1);
    if (a != b) e.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

TEST(TreeBound, NeverAboveTheOptimumAndTightOnTrees) {
  Rng rng(21);
  int loopy = 0, tight = 0;
  double worstGap = 0.0;
  for (int rep = 0; rep < 80; ++rep) {
    const int P = rng.integer(3, 5), F = rng.integer(3, P == 5 ? 5 : 6);
    LabelSet labels(P);
    const bool tree = rep % 4 == 0;
    Edges edges = tree ? test::randomTree(rng, F, true) : rep % 4 == 1 ? test::cycle(F) : randomGraph(rng, F, 3);
    const FeatureGraph graph = graphFromEdges(F, edges);
    const std::vector<float> unary = test::randomUnary(rng, F, labels.size());
    const std::vector<int> previous = rep % 2 ? test::randomLabels(rng, F, labels.size()) : std::vector<int>{};
    const double ks = rng.uniform(0.05, 0.8), kt = previous.empty() ? 0.0 : rng.uniform(0.05, 0.4);
    const test::Optimum opt = test::bruteForce(P, F, graph.edges, unary, previous, ks, kt);
    TreeBound tb(labels, graph);
    LowerBoundOptions plain;
    plain.iterations = 0;
    const double lb0 = tb.bound(unary.data(), previous, ks, kt, opt.energy, plain).bound;
    const LowerBoundResult lb = tb.bound(unary.data(), previous, ks, kt, opt.energy);
    EXPECT_LE(lb0, opt.energy + 1e-6) << "rep " << rep;
    EXPECT_LE(lb.bound, opt.energy + 1e-6) << "rep " << rep;
    EXPECT_GE(lb.bound, lb0 - 1e-9) << "iterations may only raise the bound";
    if (graph.edges.size() == static_cast<size_t>(F - 1)) {
      EXPECT_EQ(tb.numForests(), 1);
      EXPECT_NEAR(lb0, opt.energy, 1e-5) << "a tree's bound is its optimum (rep " << rep << ")";
    } else {
      EXPECT_GT(tb.numForests(), 1);
      ++loopy;
      tight += lb.relativeGap(opt.energy) < 1e-3;
      worstGap = std::max(worstGap, lb.relativeGap(opt.energy));
    }
  }
  EXPECT_GT(loopy, 40);
  RecordProperty("loopy_tight", tight);
  std::printf("tree bound on %d loopy problems: %d within 0.1%% of the optimum, worst gap %.4f\n", loopy, tight,
              worstGap);
  EXPECT_GT(tight, loopy / 2) << "the subgradient must close most gaps on small problems";
}

TEST(TreeBound, BracketsBpOnLargerGrids) {
  // No enumeration here: the bound must stay below BP's energy, and the gap is what a report would print.
  Rng rng(22);
  LabelSet labels(10);
  const FeatureGraph graph = graphFromEdges(48, test::grid(6, 8));
  const std::vector<float> unary = test::randomUnary(rng, 48, labels.size());
  BpSolver bp(labels, graph);
  std::vector<int> t;
  bp.solveFrame(unary.data(), {}, 0.3, 0.0, t);
  const double e = frameEnergy(labels, graph, unary.data(), t, {}, 0.3, 0.0).total();
  TreeBound tb(labels, graph);
  const LowerBoundResult lb = tb.bound(unary.data(), {}, 0.3, 0.0, e);
  EXPECT_LE(lb.bound, e + 1e-6);
  EXPECT_GT(lb.bound, 0.5 * e) << "a useful certificate, not the trivial bound";
  EXPECT_GE(tb.numForests(), 2);
}

TEST(TreeBound, RetargetCertifyReportsABoundUnderEveryFrameEnergy) {
  test::TempDir dir("blendmap-certify");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 30);
  const std::string base = "retarget --rig '" + rig + "' --take '" + take + "' --out '";
  auto r = test::runCli(base + dir.str("plain") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = test::runCli(base + dir.str("cert") + "' --certify");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("optimality gap"), std::string::npos) << r.output;
  // The certificate does not change the solve.
  EXPECT_EQ(test::slurp(dir.str("plain/labels.csv")), test::slurp(dir.str("cert/labels.csv")));
  const Json report = Json::parseFile(dir.str("cert/report.json"));
  int frames = 0;
  for (const Json& f : report.find("per_frame")->asArray()) {
    ASSERT_TRUE(f.contains("lower_bound"));
    EXPECT_LE(f.find("lower_bound")->asNumber(), f.find("energy")->asNumber() + 1e-9);
    EXPECT_GE(f.find("gap")->asNumber(), 0.0);
    ++frames;
  }
  EXPECT_EQ(frames, 30);
  const Json* gap = report.find("metrics")->find("optimality_gap");
  ASSERT_TRUE(gap != nullptr);
  EXPECT_LE(gap->find("median")->asNumber(), gap->find("max")->asNumber());
  EXPECT_FALSE(Json::parseFile(dir.str("plain/report.json")).find("metrics")->contains("optimality_gap"));
}

}  // namespace
}  // namespace blendmap::core
