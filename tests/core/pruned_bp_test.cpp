// Label pruning (core/solve/label_pruning.h) and BP on the pruned lists (core/solve/pruned_bp.h) against independent
// oracles: the exact optimum by enumeration never uses a pruned label; on trees BP on the lists reaches that optimum;
// on loopy graphs it picks exactly the labels of the unpruned BpSolver run from the same start for the same sweeps
// (the messages on kept labels are the same, method.md's message restricted); a heuristic cap is flagged and keeps
// each feature's cheapest label.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "core/solve/label_pruning.h"
#include "core/solve/pruned_bp.h"
#include "support/bp_problems.h"
#include "support/oracles.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

using test::Edges;
using test::Rng;

// Unaries with structure like real ones: a few cheap labels per feature, the rest spread far above.
std::vector<float> peakedUnary(Rng& rng, int F, int L) {
  std::vector<float> u(static_cast<size_t>(F) * L);
  for (float& x : u) x = static_cast<float>(rng.uniform(0.0, 1.0) < 0.2 ? rng.uniform(0.0, 0.3) : rng.uniform(1, 4));
  return u;
}

bool kept(const CandidateLabels& c, int i, int l) {
  for (int k = c.offsets[i]; k < c.offsets[i + 1]; ++k)
    if (c.labels[k] == l) return true;
  return false;
}

TEST(LabelPruning, TheOptimumNeverUsesAPrunedLabel) {
  Rng rng(7);
  int pruned = 0, total = 0;
  for (int rep = 0; rep < 60; ++rep) {
    const int P = rng.integer(3, 5), F = rng.integer(2, P == 5 ? 4 : 5);
    LabelSet labels(P);
    Edges edges = rep % 2 ? test::randomTree(rng, F, true) : test::cycle(F);
    if (F < 3) edges = test::chain(F, {0, 1});
    const FeatureGraph graph = graphFromEdges(F, edges);
    const std::vector<float> unary = peakedUnary(rng, F, labels.size());
    const std::vector<int> previous = rep % 3 ? test::randomLabels(rng, F, labels.size()) : std::vector<int>{};
    const double ks = rng.uniform(0.02, 0.4), kt = previous.empty() ? 0.0 : rng.uniform(0.02, 0.3);
    PruneOptions o;
    o.ks = ks, o.kt = kt;
    const CandidateLabels c = pruneLabels(labels, graph, unary.data(), o);
    EXPECT_EQ(c.cut, 0);
    const test::Optimum opt = test::bruteForce(P, F, graph.edges, unary, previous, ks, kt);
    for (int i = 0; i < F; ++i) EXPECT_TRUE(kept(c, i, opt.labels[i])) << "rep " << rep << " feature " << i;
    pruned += F * labels.size() - static_cast<int>(c.labels.size());
    total += F * labels.size();
  }
  // The oracle must have had something to check: a fair share of labels pruned.
  EXPECT_GT(pruned, total / 4) << pruned << " of " << total;
}

TEST(LabelPruning, ListsStayExactForSmallerWeights) {
  // Pruned for (k_s, k_t), the lists keep every label a pruning for smaller weights keeps.
  Rng rng(8);
  LabelSet labels(9);
  const FeatureGraph graph = graphFromEdges(12, test::grid(3, 4));
  const std::vector<float> unary = peakedUnary(rng, 12, labels.size());
  PruneOptions big, small;
  big.ks = 0.3, big.kt = 0.2, small.ks = 0.1, small.kt = 0.05;
  const CandidateLabels b = pruneLabels(labels, graph, unary.data(), big);
  const CandidateLabels s = pruneLabels(labels, graph, unary.data(), small);
  EXPECT_LT(s.labels.size(), b.labels.size());
  for (int i = 0; i < 12; ++i)
    for (int k = s.offsets[i]; k < s.offsets[i + 1]; ++k) EXPECT_TRUE(kept(b, i, s.labels[k]));
}

TEST(PrunedBp, ExactOnTrees) {
  Rng rng(11);
  int checked = 0;
  for (int rep = 0; rep < 80; ++rep) {
    const int P = rng.integer(3, 5), F = rng.integer(2, P == 5 ? 5 : 6);
    LabelSet labels(P);
    const FeatureGraph graph = graphFromEdges(F, test::randomTree(rng, F, true));
    const std::vector<float> unary = peakedUnary(rng, F, labels.size());
    const std::vector<int> previous = rep % 2 ? test::randomLabels(rng, F, labels.size()) : std::vector<int>{};
    const double ks = rng.uniform(0.05, 0.5), kt = previous.empty() ? 0.0 : rng.uniform(0.05, 0.3);
    const test::Optimum opt = test::bruteForce(P, F, graph.edges, unary, previous, ks, kt);
    if (opt.secondGap < 1e-4) continue;  // two optima: either is right
    PruneOptions o;
    o.ks = ks, o.kt = kt;
    BpOptions bo;
    bo.maxSweeps = F;  // enough half-sweeps to cross any tree of F nodes
    bo.tolerance = 0.0;
    PrunedBpSolver bp(labels, graph, bo);
    std::vector<int> t;
    bp.solveFrame(pruneLabels(labels, graph, unary.data(), o), previous, ks, kt, t);
    EXPECT_EQ(t, opt.labels) << "rep " << rep;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(PrunedBp, SameLabelsAsTheUnprunedSolveOnLoopyGraphs) {
  Rng rng(12);
  long features = 0, differing = 0, listed = 0, all = 0;
  for (int rep = 0; rep < 40; ++rep) {
    const int P = rng.integer(6, 14), rows = rng.integer(3, 8), cols = rng.integer(3, 8), F = rows * cols;
    LabelSet labels(P);
    const FeatureGraph graph = graphFromEdges(F, test::grid(rows, cols));
    const std::vector<float> unary = peakedUnary(rng, F, labels.size());
    const double ks = rng.uniform(0.05, 0.4), kt = rng.uniform(0.05, 0.3);
    BpOptions bo;
    bo.maxSweeps = 5;
    bo.tolerance = 0.0;    // the same number of sweeps for both (their change measures differ)
    bo.warmStart = false;  // the same start (a warm pruned solve fills labels new to a list with an estimate)
    BpSolver full(labels, graph, bo);
    PrunedBpSolver pruned(labels, graph, bo);
    PruneOptions o;
    o.ks = ks, o.kt = kt;
    // Two frames, the second with the first's labels as the temporal reference.
    std::vector<int> a, b, previous;
    for (int frame = 0; frame < 2; ++frame) {
      const std::vector<float> u = frame == 0 ? unary : peakedUnary(rng, F, labels.size());
      full.solveFrame(u.data(), previous, ks, kt, a);
      const CandidateLabels c = pruneLabels(labels, graph, u.data(), o);
      pruned.solveFrame(c, previous, ks, kt, b);
      listed += static_cast<long>(c.labels.size());
      all += static_cast<long>(F) * labels.size();
      for (int i = 0; i < F; ++i) differing += a[i] != b[i];
      features += F;
      previous = a;
    }
  }
  EXPECT_EQ(differing, 0) << differing << " of " << features << " features differ";
  EXPECT_LT(listed, all / 2) << "pruning must have removed most labels, or this proves little";
}

TEST(PrunedBp, CapIsFlaggedAndKeepsTheCheapestLabel) {
  Rng rng(13);
  LabelSet labels(12);
  const FeatureGraph graph = graphFromEdges(30, test::grid(5, 6));
  const std::vector<float> unary = peakedUnary(rng, 30, labels.size());
  PruneOptions exact, capped;
  exact.ks = capped.ks = 0.2;
  exact.kt = capped.kt = 0.1;
  capped.maxCandidates = 2;
  const CandidateLabels ce = pruneLabels(labels, graph, unary.data(), exact);
  const CandidateLabels cc = pruneLabels(labels, graph, unary.data(), capped);
  EXPECT_EQ(ce.cut, 0);
  EXPECT_GT(cc.cut, 0);
  for (int i = 0; i < 30; ++i) EXPECT_LE(cc.size(i), 2);
  // The cheapest label by R is always kept.
  for (int i = 0; i < 30; ++i) {
    const float* u = unary.data() + static_cast<size_t>(i) * labels.size();
    EXPECT_TRUE(kept(cc, i, static_cast<int>(std::min_element(u, u + labels.size()) - u)));
  }
}

TEST(PrunedBp, RetargetWithExactPruningWritesTheSameLabels) {
  // End to end through the CLI, warm starts and the temporal term included: --prune exact must not change a label.
  test::TempDir dir("blendmap-prune");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 40);
  const std::string base = "retarget --rig '" + rig + "' --take '" + take + "' --quiet --out '";
  auto r = test::runCli(base + dir.str("full") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = test::runCli(base + dir.str("exact") + "' --prune exact");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(test::slurp(dir.str("full/labels.csv")), test::slurp(dir.str("exact/labels.csv")));
  r = test::runCli(base + dir.str("capped") + "' --prune cap:1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(test::slurp(dir.str("full/labels.csv")), test::slurp(dir.str("capped/labels.csv")))
      << "one label per feature is the independent baseline, not BP: the comparison above could not fail otherwise";
  r = test::runCli(base + dir.str("bad") + "' --prune cap:0");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("cap:K"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace blendmap::core
