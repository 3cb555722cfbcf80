#include "app/options/solve_options.h"

#include <CLI/CLI.hpp>

#include "app/options/command_line.h"
#include "core/util/text_file.h"

namespace blendmap::app::options {

const ChoiceOption kSolver{"solver", "bp", core::kSolverKindNames.names(),
                           "bp: the paper's BP; independent: Pighin & Lewis baseline; global: bounded least squares, "
                           "all poses; sets: BP over pruned lists of --set-size poses per feature (a variant)"};
const ChoiceOption kDisplacement{"displacement", "auto", core::kDisplacementReferenceNames.names(),
                                 "targets relative to the rig neutral (method.md), to the take's own neutral (real "
                                 "actors), or auto: the take's unless its neutral fits the rig within its noise"};
const ChoiceOption kStableChoice{"stable-choice", "auto", core::kStableChoiceNames.names(),
                                 "automatic stable markers: those the rig's poses move least, the take's rigid "
                                 "cluster (mutual distances vary least), or auto: the take's when the rig's move more"};
const ChoiceOption kCostScale{"cost-scale", "take", core::kCostScaleNames.names(),
                              "sigma^2 of the cost normalisation (k_s, k_t are in its units): the take's typical "
                              "patch motion, the rig's pose magnitudes (method.md), or raw squared rig units"};

void SolveParamOptions::applyTo(core::SolveParams& params) const {
  params.solver = core::parseSolverKind(solver);
  params.ks = ks;
  params.kt = kt;
  params.bp.maxSweeps = maxSweeps;
  params.bp.damping = damping;
}

void declare(CLI::App& app, SolveParamOptions& v) {
  add(app, kSolver, v.solver);
  add(app, kKs, v.ks);
  add(app, kKt, v.kt);
  add(app, kMaxSweeps, v.maxSweeps);
  add(app, kDamping, v.damping);
}

std::vector<std::string> TakeOptions::stableMarkers() const {
  std::vector<std::string> out;
  for (const auto& s : core::splitFields(stable, ','))
    if (!s.empty()) out.push_back(s);
  return out;
}

void TakeOptions::applyTo(core::RetargetSetup& setup) const {
  core::AlignmentOptions& a = setup.alignment;
  a.reference = core::kDisplacementReferenceNames.parse(displacement);
  a.stableMarkers = stableMarkers();
  a.stable.choice = core::kStableChoiceNames.parse(stableChoice);
  a.neutralFrame = neutralFrame;
  a.neutralFrameLast = -1;
  if (!neutralFrames.empty()) {
    const size_t dash = neutralFrames.find('-', 1);
    const std::string first = neutralFrames.substr(0, dash);
    const std::string last = dash == std::string::npos ? first : neutralFrames.substr(dash + 1);
    const long long maxFrame = static_cast<long long>(lim::kFrameNumber.max);
    if (!checkInteger(first, 0, maxFrame).empty() || !checkInteger(last, 0, maxFrame).empty() ||
        toInteger(last) < toInteger(first))
      throw UsageError("--neutral-frames: expected A-B with frame numbers 0 <= A <= B (got '" + neutralFrames + "')");
    if (neutralFrame >= 0 && neutralFrame != toInteger(first))
      throw UsageError("--neutral-frame " + std::to_string(neutralFrame) + " and --neutral-frames " + neutralFrames +
                       " disagree; give one of them");
    a.neutralFrame = static_cast<int>(toInteger(first));
    a.neutralFrameLast = static_cast<int>(toInteger(last));
  }
  setup.cost.scale = core::kCostScaleNames.parse(costScale);
}

void declare(CLI::App& app, TakeOptions& v) {
  add(app, kDisplacement, v.displacement);
  add(app, kStable, v.stable);
  add(app, kStableChoice, v.stableChoice);
  add(app, kNeutralFrame, v.neutralFrame);
  add(app, kNeutralFrames, v.neutralFrames);
  add(app, kCostScale, v.costScale);
  add(app, kFps, v.fps);
}

}  // namespace blendmap::app::options
