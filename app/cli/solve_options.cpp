#include "app/cli/solve_options.h"

#include <CLI/CLI.hpp>

#include "app/options/command_line.h"
#include "app/options/preset.h"
#include "core/util/text_file.h"

namespace blendmap::app {

namespace {

using namespace options;
namespace lim = core::limits;

const TextOption kPreset{"preset", "PATH",
                         "JSON file of option values (e.g. assets/presets/paper.json); options given here win"};
constexpr RealOption kGlobalKt{"global-kt",
                               "L",
                               0.0,
                               lim::kGlobalKt.min,
                               lim::kGlobalKt.max,
                               "global solver: temporal weight lambda_t on |w - w_prev|^2 (normalised units)"};
const ChoiceOption kGlobalReg{"global-reg",
                              "auto",
                              {"auto", "off"},
                              "global solver: L1 and L2 weights chosen by held-out-marker cross-validation on the "
                              "take (auto) or none (off: plain bounded least squares)"};
constexpr RealOption kGlobalL1{
    "global-l1",
    "X",
    0.0,
    lim::kGlobalL1.min,
    lim::kGlobalL1.max,
    "global solver: L1 (sparsity) weight by hand, instead of --global-reg (normalised units)",
    "chosen by --global-reg"};
constexpr RealOption kGlobalL2{"global-l2",
                               "Y",
                               0.0,
                               lim::kGlobalL2.min,
                               lim::kGlobalL2.max,
                               "global solver: L2 weight on |w|^2 (towards the neutral) by hand, instead of "
                               "--global-reg (normalised units)",
                               "chosen by --global-reg"};
constexpr IntOption kSetSize{"set-size",
                             "K",
                             3,
                             static_cast<long long>(lim::kSetSize.min),
                             static_cast<long long>(lim::kSetSize.max),
                             "sets: poses per pose set"};
constexpr IntOption kSetCandidates{"set-candidates",
                                   "C",
                                   8,
                                   static_cast<long long>(lim::kSetCandidates.min),
                                   static_cast<long long>(lim::kSetCandidates.max),
                                   "sets: poses kept per feature by the ranking fit (candidates: their K-subsets)"};
constexpr FlagOption kRefit{"refit", "re-solve the chosen sets' weights jointly so the blended mesh fits the markers"};
constexpr RealOption kRefitMu{"refit-mu",
                              "M",
                              0.01,
                              lim::kRefitWeight.min,
                              lim::kRefitWeight.max,
                              "refit: pull towards the per-patch weights (normalised units)"};
constexpr RealOption kRefitSmooth{"refit-smooth",
                                  "S",
                                  0.0,
                                  lim::kRefitWeight.min,
                                  lim::kRefitWeight.max,
                                  "refit: neighbours sharing a pose agree on its weight (normalised units)"};
constexpr RealOption kRefitKt{"refit-kt",
                              "W",
                              0.0,
                              lim::kRefitWeight.min,
                              lim::kRefitWeight.max,
                              "refit: pull towards the previous frame's weights of kept poses (normalised units)"};
constexpr RealOption kTolerance{"tolerance",
                                "T",
                                1e-4,
                                lim::kTolerance.min,
                                lim::kTolerance.max,
                                "BP stops when no message changes by more than T"};
constexpr TextOption kPrune{"prune", "MODE",
                            "BP over per-feature lists of the pose pairs that can still win: exact (dead-end "
                            "elimination: the same labels; slower than the full vectorised solve today, see "
                            "BENCHMARKS.md), cap:K (exact, then at most K per feature: not exact), or off",
                            "off"};
constexpr FlagOption kCertify{"certify",
                              "bp: a lower bound on each frame's optimal energy (spanning-tree dual decomposition), "
                              "reported as the optimality gap (E - LB) / E"};
const ChoiceOption kSchedule{"schedule",
                             "causal",
                             {"causal", "take"},
                             "bp: causal (the paper: each frame after the previous) or take (then lower the whole "
                             "take's energy, temporal terms both ways, by passes over the frames)"};
constexpr FlagOption kColdStart{"cold-start", "start every frame's BP from zero messages (default: warm start)"};
const ChoiceOption kWeights{
    "weights", "simplex", {"simplex", "box"}, "pose weights: convex with the neutral (paper) or each in [0, 1]"};
const ChoiceOption kGraph{"graph",
                          "",
                          {"geodesic", "knn", "mesh"},
                          "feature graph: geodesic Voronoi, k nearest, or mesh edges",
                          "geodesic; mesh with --dense",
                          {"voronoi"}};
constexpr IntOption kK{"k", "N", 6, 1, 64, "neighbours per feature for --graph knn"};
constexpr FlagOption kDense{"dense",
                            "dense mode: every take marker is a vertex v<i>; mesh-edge graph; own-vertex blending"};
const ChoiceOption kBlend{"blend",
                          "partition",
                          {"partition", "per-pose"},
                          "partition: method.md's blend; per-pose: each pose averaged over the features whose set "
                          "holds it"};
constexpr FlagOption kConsensus{"consensus",
                                "vertices on mesh parts without markers (teeth, eyes) take per-pose consensus weights"};
constexpr RealOption kBlendRadius{
    "blend-radius", "R", 1.0, 1e-3, 1e3, "blending Gaussian sigma, in units of the median marker spacing"};
constexpr FlagOption kNoStabilize{"no-stabilize", "do not remove head motion"};
constexpr IntOption kCompensate{"compensate",
                                "R",
                                0,
                                0,
                                20,
                                "expression-compensated stabilisation: R rounds of a global expression fit and a "
                                "rigid refit on all markers after the stable-marker fit (0: stable markers only, "
                                "method.md)"};
constexpr IntOption kHoldout{
    "holdout", "K",    0,
    0,         100000, "hide every K-th marker from the solve and report held-out marker RMS (0: off; K >= 2)",
    "off"};
constexpr IntOption kMaxFrames{
    "max-frames", "N", 1000000, 1, 2147483647, "refuse takes spanning more frames (README: Limits)"};
constexpr RealOption kMaxMemory{
    "max-memory", "GB", 8, 1e-6, 1e6, "refuse inputs or jobs estimated to need more memory (README: Limits)"};
constexpr IntOption kThreads{
    "threads", "N", 0, 0, 256, "threads for unary costs, and for BP on dense graphs (0: all cores)", "all cores"};

}  // namespace

void declareSolveOptions(CLI::App& app, SolveOptionValues& v) {
  add(app, kPreset, v.preset);
  declare(app, v.solve);
  add(app, kGlobalKt, v.globalKt);
  v.globalRegOption = add(app, kGlobalReg, v.globalReg);
  v.globalL1Option = add(app, kGlobalL1, v.globalL1);
  v.globalL2Option = add(app, kGlobalL2, v.globalL2);
  add(app, kSetSize, v.setSize);
  add(app, kSetCandidates, v.setCandidates);
  add(app, kRefit, v.refit);
  add(app, kRefitMu, v.refitMu);
  add(app, kRefitSmooth, v.refitSmooth);
  add(app, kRefitKt, v.refitKt);
  add(app, kTolerance, v.tolerance);
  add(app, kColdStart, v.coldStart);
  add(app, kPrune, v.prune);
  add(app, kCertify, v.certify);
  add(app, kSchedule, v.schedule);
  v.weightsOption = add(app, kWeights, v.weights);
  add(app, kGraph, v.graph);
  add(app, kK, v.k);
  add(app, kDense, v.dense);
  add(app, kBlend, v.blend);
  add(app, kConsensus, v.consensus);
  add(app, kBlendRadius, v.blendRadius);
  declare(app, v.take);
  add(app, kNoStabilize, v.noStabilize);
  add(app, kCompensate, v.compensate);
  add(app, kHoldout, v.holdout);
  add(app, kThreads, v.threads);
  add(app, kMaxFrames, v.maxFrames);
  add(app, kMaxMemory, v.maxMemoryGb);
}

void readSolveOptions(CLI::App& app, const SolveOptionValues& v, core::RetargetJob& job) {
  if (!v.preset.empty()) applyPreset(app, v.preset);
  if (v.holdout == 1)
    throw UsageError(app.get_name() + ": --holdout 1 would hide every marker; use K >= 2 (5 hides every fifth)");
  v.solve.applyTo(job.params);
  job.params.global.temporal = v.globalKt;
  const bool byHand = v.globalL1Option->count() > 0 || v.globalL2Option->count() > 0;
  if (byHand && v.globalRegOption->count() > 0)
    throw UsageError(app.get_name() +
                     ": --global-l1 / --global-l2 set the global solver's weights by hand; drop "
                     "--global-reg " +
                     v.globalReg + " (or drop them to let --global-reg decide)");
  job.params.global.regularisation = byHand                 ? core::GlobalRegularisation::Manual
                                     : v.globalReg == "off" ? core::GlobalRegularisation::Off
                                                            : core::GlobalRegularisation::Auto;
  job.params.global.l1 = v.globalL1;
  job.params.global.l2 = v.globalL2;
  job.params.bp.tolerance = v.tolerance;
  job.params.bp.warmStart = !v.coldStart;
  job.params.certify = v.certify;
  job.params.schedule = core::kScheduleNames.parse(v.schedule.empty() ? "causal" : v.schedule);
  {
    const std::string mode = v.prune.empty() ? "off" : v.prune;
    long cap = 0;
    if (mode == "exact") {
      job.params.bp.prune = true;
    } else if (mode == "off") {
      job.params.bp.prune = false;
    } else if (mode.rfind("cap:", 0) == 0 && core::parseInt(mode.substr(4), cap) && cap >= 1 && cap <= 100000) {
      job.params.bp.prune = true;
      job.params.bp.pruneCap = static_cast<int>(cap);
    } else {
      throw UsageError("--prune '" + mode + "': use off, exact or cap:K (K >= 1)");
    }
  }
  job.params.sets.setSize = v.setSize;
  job.params.sets.candidatePoses = v.setCandidates;
  job.params.refit.enabled = v.refit;
  job.params.refit.regularisation = v.refitMu;
  job.params.refit.smoothness = v.refitSmooth;
  job.params.refit.temporal = v.refitKt;
  const core::WeightDomain domain = v.weights == "simplex" ? core::WeightDomain::Simplex : core::WeightDomain::Box;
  job.setup.cost.domain = domain;
  if (v.weightsOption->count() > 0) job.params.sets.domain = domain;  // else the pose-set solver's own default
  job.setup.graph.kind = core::parseGraphKind(!v.graph.empty() ? v.graph : v.dense ? "mesh" : "geodesic");
  job.setup.graph.k = v.k;
  job.setup.blend.ownVertex = v.dense;
  job.setup.poseBlend.mode = v.blend == "per-pose" ? core::SetBlendMode::PerPose : core::SetBlendMode::Partition;
  job.setup.poseBlend.consensusOffSurface = v.consensus;
  job.setup.blend.radius = v.blendRadius;
  v.take.applyTo(job.setup);
  job.setup.alignment.stabilize = !v.noStabilize;
  job.setup.alignment.expressionRounds = v.compensate;
  job.holdout = v.holdout;
  job.setup.threads = v.threads;
  job.params.bp.threads = job.setup.threads;  // 0: all cores on large (dense) graphs, one thread otherwise
  job.fps = v.take.fps;
  job.limits.maxFrames = v.maxFrames;
  job.limits.maxBytes = 1e9 * v.maxMemoryGb;
}

core::RetargetJob retargetJobOf(const std::vector<std::string>& words, const std::string& context) {
  CLI::App a("retarget options", context);
  SolveOptionValues values;
  declareSolveOptions(a, values);
  options::parseCommandLine(a, words);
  core::RetargetJob job;
  readSolveOptions(a, values, job);
  return job;
}

}  // namespace blendmap::app
