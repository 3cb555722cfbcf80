#include "app/options/solve_options.h"

#include <CLI/CLI.hpp>

#include "core/util/text_file.h"

namespace blendmap::app::options {

const ChoiceOption kSolver{"solver", "bp", core::kSolverKindNames.names(),
                           "bp: the paper's BP; independent: Pighin & Lewis baseline; global: bounded least squares, "
                           "all poses; sets: BP over pruned lists of --set-size poses per feature (a variant)"};
const ChoiceOption kDisplacement{"displacement",
                                 "rig",
                                 {"rig", "take"},
                                 "targets relative to the rig neutral (method.md) or to the take's neutral frame "
                                 "(real actors)"};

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

void declare(CLI::App& app, TakeOptions& v) {
  add(app, kDisplacement, v.displacement);
  add(app, kStable, v.stable);
  add(app, kNeutralFrame, v.neutralFrame);
  add(app, kFps, v.fps);
}

}  // namespace blendmap::app::options
