// Dense mode on ICT-FaceKit's face area: every vertex 0-9408 a feature (9,409), mesh edges as the graph, 1,596 labels.
// Per frame: projection and unary costs of all features, then causal BP warm-started from the previous frame.

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "bench_data.h"
#include "bench_results.h"
#include "core/math/kernels.h"

namespace blendmap::bench {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void dense(benchmark::State& state, int threads) {
  DenseData& d = denseData();
  core::Retargeter& r = *d.retargeter;
  const core::PatchCostModel& model = r.costs();
  core::SolveParams params = paperParams();
  params.bp.threads = threads;
  const int first = 28, last = r.numFrames() - 1;  // two neutral frames, then the performance
  const int F = r.numFeatures(), L = r.labels().size();
  std::vector<Eigen::MatrixXd> disp;
  for (int f = first; f <= last; ++f) disp.push_back(r.featureDisplacements(f));
  std::vector<float> unary(static_cast<size_t>(F) * L);
  core::BpSolver bp(r.labels(), r.graph(), params.bp);
  std::vector<int> previous, labels;
  double unaryS = 0.0, bpS = 0.0, sweeps = 0.0, sent = 0.0;
  const int frames = static_cast<int>(disp.size());
  for (auto _ : state) {
    bp.resetMessages();
    previous.clear();
    unaryS = bpS = sweeps = sent = 0.0;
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
      previous = labels;
    }
    benchmark::DoNotOptimize(labels.data());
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
  results().note("dense_bytes_per_cached_frame", static_cast<double>(cachedFrame));
  results().note("dense_bp_state_bytes", static_cast<double>(bp.memoryBytes()));
  results().note("dense_mean_sweeps", sweeps / frames);
}

void BM_DenseFrame(benchmark::State& state) {
  dense(state, 2);
}
void BM_DenseFrameOneThread(benchmark::State& state) {
  dense(state, 1);
}

BENCHMARK(BM_DenseFrame)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_DenseFrameOneThread)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1)->UseRealTime();

}  // namespace
}  // namespace blendmap::bench
