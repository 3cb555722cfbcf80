#pragma once
// The solver, cost, graph, blending and alignment options of `retarget`, `demo` and eval's variants. Those the
// studio takes too (solver, k_s, k_t, sweeps, damping, displacement, stable markers, neutral frame, fps) are
// declared in app/options/solve_options.h; the rest here, once, with the same spec types.

#include <string>
#include <vector>

#include "app/options/solve_options.h"
#include "core/pipeline/pipeline.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace blendmap::app {

/// Every solve option as parsed (before --preset fills what the command line left out).
struct SolveOptionValues {
  std::string preset;
  options::SolveParamOptions solve;
  options::TakeOptions take;
  std::string globalReg;
  double globalL1 = 0, globalL2 = 0;
  CLI::Option* globalRegOption = nullptr;  ///< --global-reg given
  CLI::Option* globalL1Option = nullptr;   ///< --global-l1 given (the weights are then set by hand)
  CLI::Option* globalL2Option = nullptr;   ///< --global-l2 given
  double globalKt = 0, tolerance = 0, refitMu = 0, refitSmooth = 0, refitKt = 0, blendRadius = 0;
  long long maxFrames = 0;  ///< --max-frames (core::Limits)
  double maxMemoryGb = 0;   ///< --max-memory, in GB (core::Limits)
  int setSize = 0, setCandidates = 0, k = 0, compensate = 0, holdout = 0, threads = 0;
  bool refit = false, coldStart = false, dense = false, consensus = false, noStabilize = false, certify = false;
  std::string weights, graph, blend, prune, schedule;
  CLI::Option* weightsOption = nullptr;  ///< --weights given (it then also sets the pose-set solver's domain)
};

/// Declares --preset, --solver, --ks, --kt, --max-sweeps, ... on `app`, bound to `values`.
void declareSolveOptions(CLI::App& app, SolveOptionValues& values);
/// Applies --preset (if given) and writes the options into the job's setup, params, holdout and fps.
void readSolveOptions(CLI::App& app, const SolveOptionValues& values, core::RetargetJob& job);
/// The retarget job that the solve options `words` (e.g. {"--ks", "0.2", "--solver", "independent"}) make, as
/// `retarget` would read them; `context` names the caller in errors (a batch manifest, an eval variant). Throws
/// UsageError for an unknown or malformed option.
core::RetargetJob retargetJobOf(const std::vector<std::string>& words, const std::string& context);

}  // namespace blendmap::app
