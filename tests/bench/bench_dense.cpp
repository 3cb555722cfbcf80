// Dense mode on ICT-FaceKit's face area: every vertex 0-9408 a feature (9,409), mesh edges as the graph, 1,596 labels.
// Per frame: projection and unary costs of all features, then causal BP warm-started from the previous frame.

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "bench_data.h"
#include "bench_results.h"
#include "core/math/kernels.h"
#include "core/solve/energy.h"

namespace blendmap::bench {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Per frame of the last unpruned run: labels and energy, what the pruned runs are compared against.
std::vector<std::vector<int>>& referenceLabels() {
  static std::vector<std::vector<int>> labels;
  return labels;
}
std::vector<double>& referenceEnergy() {
  static std::vector<double> energy;
  return energy;
}

void dense(benchmark::State& state, int threads, bool prune = false, int cap = 0) {
  DenseData& d = denseData();
  core::Retargeter& r = *d.retargeter;
  const core::PatchCostModel& model = r.costs();
  core::SolveParams params = paperParams();
  params.bp.threads = threads;
  params.bp.prune = prune;
  params.bp.pruneCap = cap;
  const int first = 28, last = r.numFrames() - 1;  // two neutral frames, then the performance
  const int F = r.numFeatures(), L = r.labels().size();
  std::vector<Eigen::MatrixXd> disp;
  for (int f = first; f <= last; ++f) disp.push_back(r.featureDisplacements(f));
  std::vector<float> unary(static_cast<size_t>(F) * L);
  core::BpSolver bp(r.labels(), r.graph(), params.bp);
  std::vector<int> previous, labels;
  double unaryS = 0.0, bpS = 0.0, sweeps = 0.0, sent = 0.0, candidates = 0.0, energy = 0.0, refEnergy = 0.0;
  long agree = 0, compared = 0;
  std::vector<std::vector<int>> runLabels;
  std::vector<double> runEnergy;
  const int frames = static_cast<int>(disp.size());
  for (auto _ : state) {
    bp.resetMessages();
    previous.clear();
    unaryS = bpS = sweeps = sent = candidates = energy = refEnergy = 0.0;
    agree = compared = 0;
    runLabels.clear();
    runEnergy.clear();
    for (int k = 0; k < frames; ++k) {
      auto t0 = Clock::now();
      const core::FrameProjection pr = model.project(disp[k]);
      model.unary(pr, unary.data(), threads);
      unaryS += secondsSince(t0);
      t0 = Clock::now();
      const core::BpFrameStats st = bp.solveFrame(unary.data(), previous, params.ks, params.kt, labels);
      sweeps += st.sweeps;
      sent += static_cast<double>(st.messages);
      bpS += secondsSince(t0);
      candidates += st.candidates;
      // The causal energy of the frame (method.md), against the unpruned run's on the same frame.
      const double e =
          core::frameEnergy(r.labels(), r.graph(), unary.data(), labels, previous, params.ks, params.kt).total();
      energy += e;
      runEnergy.push_back(e);
      runLabels.push_back(labels);
      if (prune && referenceLabels().size() == static_cast<size_t>(frames)) {
        refEnergy += referenceEnergy()[k];
        for (int i = 0; i < F; ++i) agree += labels[i] == referenceLabels()[k][i];
        compared += F;
      }
      previous = labels;
    }
    benchmark::DoNotOptimize(labels.data());
  }
  if (!prune) {
    referenceLabels() = runLabels;
    referenceEnergy() = runEnergy;
  } else {
    state.counters["candidates_per_feature"] = candidates / frames;
    if (compared > 0) {
      state.counters["labels_as_unpruned"] = static_cast<double>(agree) / static_cast<double>(compared);
      state.counters["energy_vs_unpruned"] = energy / refEnergy - 1.0;
    }
  }
  state.counters["frames"] = frames;
  state.counters["unary_s_per_frame"] = unaryS / frames;
  state.counters["bp_s_per_frame"] = bpS / frames;
  state.counters["mean_sweeps"] = sweeps / frames;
  state.counters["messages_per_frame"] = sent / frames;
  state.counters["features"] = F;
  state.counters["edges"] = static_cast<double>(r.graph().edges.size());
  state.SetLabel(std::to_string(threads) + " threads, " + core::simd::kernels().name);
  const size_t cachedFrame = r.frameCosts(first + frames / 2)->bytes();
  const std::string tag = prune ? (cap ? "dense_capped_" : "dense_pruned_") : "dense_";
  if (!prune) results().note("dense_bytes_per_cached_frame", static_cast<double>(cachedFrame));
  results().note(tag + "bp_state_bytes", static_cast<double>(bp.memoryBytes()));
  results().note(tag + "mean_sweeps", sweeps / frames);
}

void BM_DenseFrame(benchmark::State& state) {
  dense(state, 2);
}
void BM_DenseFrameOneThread(benchmark::State& state) {
  dense(state, 1);
}

// Pruned lists (label_pruning.h), exact and with caps of 64 and 16 labels per feature; each compared, frame by frame,
// with the unpruned run before it (labels and energy).
void BM_DenseFramePruned(benchmark::State& state) {
  dense(state, 1, true);
}
void BM_DenseFramePrunedCap64(benchmark::State& state) {
  dense(state, 1, true, 64);
}
void BM_DenseFramePrunedCap16(benchmark::State& state) {
  dense(state, 1, true, 16);
}

BENCHMARK(BM_DenseFrame)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_DenseFrameOneThread)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1)->UseRealTime();
BENCHMARK(BM_DenseFramePruned)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1)->UseRealTime();
BENCHMARK(BM_DenseFramePrunedCap64)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1)->UseRealTime();
BENCHMARK(BM_DenseFramePrunedCap16)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1)->UseRealTime();

}  // namespace
}  // namespace blendmap::bench
