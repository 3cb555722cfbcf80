// BpSolver's speed options must not change a single bit: sweeps on several threads (features in dependency levels
// of the index order) and skipping messages whose inputs did not change give the labels, sweep counts, changes and
// beliefs of the plain serial solve that sends every message, frame after frame (warm starts), on loopy graphs.

#include <gtest/gtest.h>

#include <cstdio>
#include <thread>
#include <vector>

#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::Rng;
using Edges = std::vector<std::pair<int, int>>;

// A triangulated grid numbered row by row (like a mesh), or a random graph, or a star (one level holds all leaves).
Edges meshLike(int rows, int cols) {
  Edges e;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int v = r * cols + c;
      if (c + 1 < cols) e.emplace_back(v, v + 1);
      if (r + 1 < rows) e.emplace_back(v, v + cols);
      if (c + 1 < cols && r + 1 < rows) e.emplace_back(v, v + cols + 1);
    }
  return e;
}

Edges randomGraph(Rng& rng, int F) {
  Edges e;
  for (int i = 1; i < F; ++i) e.emplace_back(i, rng.integer(0, i - 1));
  for (int k = 0; k < 2 * F; ++k) e.emplace_back(rng.integer(0, F - 1), rng.integer(0, F - 1));
  return e;
}

struct TakeRun {
  std::vector<std::vector<int>> labels;
  std::vector<BpFrameStats> stats;
  std::vector<std::vector<float>> beliefs;  ///< last frame, all features
};

TakeRun solveTake(const LabelSet& labels, const FeatureGraph& graph, const std::vector<std::vector<float>>& unaries,
                  const std::vector<double>& ks, BpOptions options) {
  BpSolver bp(labels, graph, options);
  TakeRun out;
  std::vector<int> prev, t;
  for (size_t f = 0; f < unaries.size(); ++f) {
    out.stats.push_back(bp.solveFrame(unaries[f].data(), prev, ks[f], f ? 0.15 : 0.0, t));
    out.labels.push_back(t);
    prev = t;
  }
  out.beliefs.assign(graph.numFeatures(), std::vector<float>(labels.size()));
  for (int i = 0; i < graph.numFeatures(); ++i) bp.beliefs(i, out.beliefs[i].data());
  return out;
}

void expectSame(const TakeRun& a, const TakeRun& b, const std::string& what) {
  ASSERT_EQ(a.labels, b.labels) << what;
  for (size_t f = 0; f < a.stats.size(); ++f) {
    EXPECT_EQ(a.stats[f].sweeps, b.stats[f].sweeps) << what << " frame " << f;
    EXPECT_EQ(a.stats[f].change, b.stats[f].change) << what << " frame " << f;
    EXPECT_EQ(a.stats[f].converged, b.stats[f].converged) << what << " frame " << f;
  }
  for (size_t i = 0; i < a.beliefs.size(); ++i)
    for (size_t l = 0; l < a.beliefs[i].size(); ++l) ASSERT_EQ(a.beliefs[i][l], b.beliefs[i][l]) << what;
}

TEST(BpParallel, ThreadsAndSkippingGiveTheSerialResultBitwise) {
  Rng rng(21);
  int problems = 0;
  for (int rep = 0; rep < 10; ++rep) {
    const int P = rng.integer(3, 14);
    const LabelSet labels(P);
    const int L = labels.size();
    Edges edges;
    int F = 0;
    switch (rep % 3) {
      case 0:
        F = 6 * 7, edges = meshLike(6, 7);
        break;
      case 1:
        F = rng.integer(5, 60), edges = randomGraph(rng, F);
        break;
      case 2:
        F = 25;
        for (int i = 1; i < F; ++i) edges.emplace_back(0, i);
        break;
    }
    const FeatureGraph graph = graphFromEdges(F, edges);
    std::vector<std::vector<float>> unaries(5, std::vector<float>(static_cast<size_t>(F) * L));
    std::vector<double> ks;
    for (auto& u : unaries) {
      for (float& x : u) x = static_cast<float>(rep % 2 ? rng.integer(0, 4) * 0.2 : rng.uniform(0, 2));
      ks.push_back(rng.uniform(0.05, 0.6));
    }
    BpOptions plain;
    plain.maxSweeps = 8;
    plain.skipUnchanged = false;
    const TakeRun reference = solveTake(labels, graph, unaries, ks, plain);
    for (int threads : {1, 2, 3}) {
      for (bool skip : {false, true}) {
        BpOptions o = plain;
        o.threads = threads;
        o.skipUnchanged = skip;
        expectSame(reference, solveTake(labels, graph, unaries, ks, o),
                   "rep " + std::to_string(rep) + " threads " + std::to_string(threads) + (skip ? " skip" : ""));
      }
    }
    ++problems;
  }
  EXPECT_EQ(problems, 10);
}

TEST(BpParallel, SkippingSavesWorkOnceMessagesSettle) {
  // Not a correctness property, a check that the option does something: messages that reached their fixed point are
  // not sent again, so fewer messages are sent than without skipping (the same labels).
  Rng rng(22);
  const LabelSet labels(8);
  const FeatureGraph graph = graphFromEdges(42, meshLike(6, 7));
  std::vector<float> u(42 * labels.size());
  for (float& x : u) x = static_cast<float>(rng.uniform(0, 2));
  BpOptions o;
  o.maxSweeps = 30;
  o.tolerance = 0.0;  // never converged: every sweep runs
  BpSolver bp(labels, graph, o);
  o.skipUnchanged = false;
  BpSolver all(labels, graph, o);
  std::vector<int> t, t2;
  const BpFrameStats s = bp.solveFrame(u.data(), {}, 0.3, 0.0, t);
  const BpFrameStats s2 = all.solveFrame(u.data(), {}, 0.3, 0.0, t2);
  EXPECT_EQ(t, t2);
  EXPECT_EQ(s.sweeps, 30);
  EXPECT_EQ(s2.messages, 30L * 2 * all.numMessages());
  EXPECT_LT(s.messages, s2.messages) << s.messages << " of " << s2.messages;
  std::printf("[ skip ] %ld of %ld messages sent over 30 sweeps\n", s.messages, s2.messages);
}

TEST(BpParallel, AutoThreadsUseThePoolOnLargeGraphs) {
  // threads = 0 means every core from kAutoThreadFeatures features on: the sweeps must then run on the pool (they
  // once ran serially whatever the count, because the sweep tested the option instead of the resolved count), and
  // still give the serial result bitwise. Below the size they run on the calling thread.
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  if (cores < 2) GTEST_SKIP() << "one hardware thread: threads = 0 resolves to 1";
  Rng rng(23);
  const LabelSet labels(4);
  const int rows = 40, cols = (kAutoThreadFeatures + rows - 1) / rows;
  const FeatureGraph large = graphFromEdges(rows * cols, meshLike(rows, cols));
  const FeatureGraph small = graphFromEdges(6 * 7, meshLike(6, 7));
  for (const FeatureGraph* graph : {&large, &small}) {
    const int F = graph->numFeatures();
    std::vector<std::vector<float>> unaries(3, std::vector<float>(static_cast<size_t>(F) * labels.size()));
    for (auto& u : unaries)
      for (float& x : u) x = static_cast<float>(rng.uniform(0, 2));
    const std::vector<double> ks(unaries.size(), 0.3);
    BpOptions serial;
    serial.threads = 1;
    BpOptions automatic = serial;
    automatic.threads = 0;
    const TakeRun one = solveTake(labels, *graph, unaries, ks, serial);
    const TakeRun all = solveTake(labels, *graph, unaries, ks, automatic);
    const int expected = F >= kAutoThreadFeatures ? cores : 1;
    EXPECT_EQ(BpSolver(labels, *graph, automatic).effectiveThreads(), expected) << F << " features";
    for (size_t f = 0; f < unaries.size(); ++f) {
      EXPECT_EQ(one.stats[f].sweepThreads, 1) << F << " features, frame " << f;
      EXPECT_EQ(all.stats[f].sweepThreads, expected) << F << " features, frame " << f;
    }
    expectSame(one, all, std::to_string(F) + " features, threads 0 against 1");
  }
}

}  // namespace
}  // namespace blendmap::core
