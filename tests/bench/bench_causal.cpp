// The 100-marker ICT-FaceKit take: causal BP (fast engine vs the plain double reference), a one-frame re-solve after a
// k change, one BP iteration (fast vs textbook message), and the unary costs alone.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "bench_data.h"
#include "bench_results.h"
#include "core/math/kernels.h"
#include "core/retarget/reference_solver.h"
#include "core/solve/energy.h"

namespace blendmap::bench {
namespace {

using core::BpSolver;
using core::FrameProjection;

// Target displacements of every frame (alignment is not part of "unary costs plus BP").
const std::vector<Eigen::MatrixXd>& displacements() {
  static const std::vector<Eigen::MatrixXd> d = [] {
    core::Retargeter& r = *benchData().retargeter100;
    std::vector<Eigen::MatrixXd> out(benchFrames());
    for (int f = 0; f < benchFrames(); ++f) out[f] = r.featureDisplacements(f);
    return out;
  }();
  return d;
}

// What the fast run produced, for the comparison with the reference.
struct CausalResult {
  std::vector<std::vector<int>> labels;
  std::vector<double> energy;
  double sweeps = 0.0;
};
CausalResult& fastResult() {
  static CausalResult r;
  return r;
}

// Causal BP over the take on one thread: per frame the projection and unary costs of all features (computed fresh,
// into one reused buffer) and a BP solve warm-started from the previous frame.
// `bpThreads` and `warm` are the variants that show what threads and warm starts are worth on this graph.
void causalFast(benchmark::State& state, int bpThreads, bool warm, CausalResult& out) {
  core::Retargeter& r = *benchData().retargeter100;
  const core::PatchCostModel& model = r.costs();
  core::SolveParams params = paperParams();
  params.bp.threads = bpThreads;
  const int nf = benchFrames(), F = r.numFeatures(), L = r.labels().size();
  const auto& disp = displacements();
  std::vector<float> unary(static_cast<size_t>(F) * L);
  BpSolver bp(r.labels(), r.graph(), params.bp);
  out.labels.assign(nf, {});
  int sweeps = 0;
  for (auto _ : state) {
    bp.resetMessages();
    sweeps = 0;
    for (int f = 0; f < nf; ++f) {
      if (!warm) bp.resetMessages();
      const FrameProjection pr = model.project(disp[f]);
      model.unary(pr, unary.data());
      sweeps +=
          bp.solveFrame(unary.data(), f ? out.labels[f - 1] : std::vector<int>{}, params.ks, params.kt, out.labels[f])
              .sweeps;
    }
    benchmark::DoNotOptimize(out.labels.back().data());
  }
  // Energies of the labels reached (outside the timing), with the engine's float unaries.
  out.energy.assign(nf, 0.0);
  for (int f = 0; f < nf; ++f) {
    const FrameProjection pr = model.project(disp[f]);
    model.unary(pr, unary.data());
    out.energy[f] = core::frameEnergy(r.labels(), r.graph(), unary.data(), out.labels[f],
                                      f ? out.labels[f - 1] : std::vector<int>{}, params.ks, params.kt)
                        .total();
  }
  out.sweeps = static_cast<double>(sweeps) / nf;
  state.counters["frames"] = nf;
  state.counters["frames_per_s"] = benchmark::Counter(nf, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["mean_sweeps"] = out.sweeps;
  state.SetLabel(core::simd::kernels().name);
}

void BM_CausalFast(benchmark::State& state) {
  causalFast(state, 1, true, fastResult());
}

// Variants: two threads for the sweeps (bitwise the same labels), and messages reset every frame (no warm start).
void BM_CausalFastTwoThreads(benchmark::State& state) {
  CausalResult out;
  causalFast(state, 2, true, out);
  results().note("two_threads_same_labels", out.labels == fastResult().labels ? 1.0 : 0.0);
}
void BM_CausalFastColdStart(benchmark::State& state) {
  CausalResult out;
  causalFast(state, 1, false, out);
  double e = 0.0, eWarm = 0.0;
  for (size_t f = 0; f < out.energy.size() && f < fastResult().energy.size(); ++f)
    e += out.energy[f], eWarm += fastResult().energy[f];
  results().note("cold_start_energy_over_warm", eWarm > 0.0 ? e / eWarm : 0.0);
}

// The same take through the plain double-precision reference (reference_solver.h).
void BM_CausalReferenceDouble(benchmark::State& state) {
  core::Retargeter& r = *benchData().retargeter100;
  const core::SolveParams params = paperParams();
  const int nf = benchFrames();
  const auto& disp = displacements();
  std::vector<core::ReferenceFrame> frames(nf);
  for (auto _ : state) {
    core::ReferenceSolver ref(r.rig(), r.featureVertices(), r.graph(), r.setup().cost);
    for (int f = 0; f < nf; ++f)
      frames[f] =
          ref.solveFrame(disp[f], f ? frames[f - 1].labels : std::vector<int>{}, params.ks, params.kt, params.bp);
    benchmark::DoNotOptimize(frames.back().labels.data());
  }
  // Agreement with the fast run (same labels up to float rounding; energies side by side).
  const CausalResult& fast = fastResult();
  if (static_cast<int>(fast.labels.size()) == nf) {
    long same = 0, total = 0;
    double eFast = 0.0, eRef = 0.0, sweeps = 0.0;
    for (int f = 0; f < nf; ++f) {
      for (size_t i = 0; i < frames[f].labels.size(); ++i) same += frames[f].labels[i] == fast.labels[f][i];
      total += static_cast<long>(frames[f].labels.size());
      eFast += fast.energy[f];
      eRef += frames[f].energy;
      sweeps += frames[f].sweeps;
    }
    state.counters["same_labels"] = static_cast<double>(same) / total;
    state.counters["energy_fast_over_ref"] = eFast / eRef;
    state.counters["mean_sweeps"] = sweeps / nf;
    results().note("causal_same_labels", static_cast<double>(same) / total);
    results().note("causal_energy_fast_over_reference", eFast / eRef);
  }
  state.counters["frames"] = nf;
  state.counters["frames_per_s"] = benchmark::Counter(nf, benchmark::Counter::kIsIterationInvariantRate);
}

// One frame re-solved after a k change, as the studio does for the visible frame: cached unaries, the solver's
// messages from the previous solve of this frame (another k), Retargeter::solveFrame (BP, weights and energy).
void resolve(benchmark::State& state, bool changeKs) {
  core::Retargeter& r = *benchData().retargeter100;
  static core::TakeSolution base = [&] {
    r.precompute();
    return r.solve(paperParams());
  }();
  const int f = std::min(200, r.numFrames() - 1);
  core::SolveParams params = paperParams();
  std::unique_ptr<BpSolver> visible = r.makeBpSolver(params.bp);
  r.solveFrame(f, &base.frames[f - 1], params, visible.get());
  long n = 0;
  double sweeps = 0;
  for (auto _ : state) {
    const double k = (n++ % 2) ? 0.1 : 0.12;
    (changeKs ? params.ks : params.kt) = k;
    const core::FrameSolution s = r.solveFrame(f, &base.frames[f - 1], params, visible.get());
    sweeps += s.iterations();
    benchmark::DoNotOptimize(s.pairs().labels.data());
  }
  state.counters["mean_sweeps"] = sweeps / std::max<long>(1, n);
  state.SetLabel(std::string("frame ") + std::to_string(f) +
                 (changeKs ? ", k_s 0.10 <-> 0.12" : ", k_t 0.10 <-> 0.12"));
}
void BM_ResolveAfterKsChange(benchmark::State& state) {
  resolve(state, true);
}
void BM_ResolveAfterKtChange(benchmark::State& state) {
  resolve(state, false);
}

// One BP iteration (a forward and a backward sweep, from the frame's start: every message dirty) on frame 200's costs,
// by message kind; the fast message with and without skipping unchanged messages.
void bpIteration(benchmark::State& state, bool fastMessages, bool simd, bool skip = true) {
  core::Retargeter& r = *benchData().retargeter100;
  r.precompute();
  const int f = std::min(200, r.numFrames() - 1);
  auto costs = r.frameCosts(f);
  core::SolveParams params = paperParams();
  params.bp.maxSweeps = 1;
  params.bp.tolerance = 0.0;
  params.bp.fastMessages = fastMessages;
  params.bp.simd = simd;
  params.bp.skipUnchanged = skip;
  BpSolver bp(r.labels(), r.graph(), params.bp);
  std::vector<int> previous, labels;
  core::solveIndependent(r.frameCosts(f - 1)->unary.data(), r.numFeatures(), r.labels().size(), previous);
  for (auto _ : state) {
    bp.solveFrame(costs->unary.data(), previous, params.ks, params.kt, labels);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["messages"] = 2.0 * bp.numMessages();
}
void BM_BpIterationFast(benchmark::State& state) {
  bpIteration(state, true, true);
}
void BM_BpIterationFastNoSkip(benchmark::State& state) {
  bpIteration(state, true, true, false);
}
void BM_BpIterationFastScalar(benchmark::State& state) {
  bpIteration(state, true, false);
}
void BM_BpIterationTextbook(benchmark::State& state) {
  bpIteration(state, false, false);
}

// The unary costs of one frame (projection and all labels of all features), and the label kernel alone.
void BM_UnaryFrame(benchmark::State& state) {
  core::Retargeter& r = *benchData().retargeter100;
  const core::PatchCostModel& model = r.costs();
  const auto& disp = displacements();
  const int f = std::min(200, benchFrames() - 1);
  std::vector<float> unary(static_cast<size_t>(r.numFeatures()) * r.labels().size());
  for (auto _ : state) {
    const FrameProjection pr = model.project(disp[f]);
    model.unary(pr, unary.data());
    benchmark::DoNotOptimize(unary.data());
  }
  results().note("bytes_per_cached_frame_100_markers", static_cast<double>(r.frameCosts(f)->bytes()));
}
// The engine's own path (Retargeter::frameCosts: gather the frame's displacements, project, allocate, compute) over
// every frame of the take, one thread, nothing cached: what `retarget` reports as unary time, without threads.
void BM_UnaryThroughRetargeter(benchmark::State& state) {
  BenchData& b = benchData();
  core::RetargetSetup setup;
  setup.unaryCacheBytes = 0;  // every frame computed afresh
  setup.threads = 1;
  core::Retargeter r(b.rig, std::make_shared<const core::Take>(b.take100.take), b.take100.map.vertices, setup);
  const int nf = benchFrames();
  for (auto _ : state)
    for (int f = 0; f < nf; ++f) benchmark::DoNotOptimize(r.frameCosts(f)->unary.data());
  state.counters["frames"] = nf;
}
void BM_UnaryKernelOnly(benchmark::State& state) {
  core::Retargeter& r = *benchData().retargeter100;
  const core::PatchCostModel& model = r.costs();
  const FrameProjection pr = model.project(displacements()[std::min(200, benchFrames() - 1)]);
  std::vector<float> unary(static_cast<size_t>(r.numFeatures()) * r.labels().size());
  for (auto _ : state) {
    model.unary(pr, unary.data());
    benchmark::DoNotOptimize(unary.data());
  }
}

BENCHMARK(BM_CausalFast)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_CausalFastTwoThreads)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK(BM_CausalFastColdStart)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK(BM_CausalReferenceDouble)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_ResolveAfterKsChange)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_ResolveAfterKtChange)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_BpIterationFast)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_BpIterationFastNoSkip)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_BpIterationFastScalar)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK(BM_BpIterationTextbook)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_UnaryFrame)->Unit(benchmark::kMillisecond)->Repetitions(5);
BENCHMARK(BM_UnaryThroughRetargeter)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK(BM_UnaryKernelOnly)->Unit(benchmark::kMillisecond)->Repetitions(5);

}  // namespace
}  // namespace blendmap::bench
