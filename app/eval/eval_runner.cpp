#include "app/eval/eval_runner.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <sstream>

#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "core/pipeline/evaluation.h"
#include "core/util/error.h"

namespace blendmap::app {

core::RetargetJob parseVariantOptions(const std::string& options) {
  std::istringstream in(options);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return retargetJobOf(words, "blendmap retarget");
}

EvalRun runEvalVariant(const std::shared_ptr<const core::Rig>& rigPtr, const EvalTake& t, const EvalVariant& v,
                       const EvalInspect& inspect) {
  EvalRun run;
  run.variant = v;
  run.take = t.name;
  try {
    core::RetargetJob job = parseVariantOptions(t.baseOptions + " " + v.options);
    core::RetargetSetup setup = job.setup;
    for (int m : core::holdoutMarkers(t.take->numMarkers(), job.holdout)) setup.excludedMarkers.push_back(m);
    setup.threads = 2;
    core::Retargeter r(rigPtr, t.take, t.vertices, setup);
    if (job.params.solver != core::SolverKind::Global) r.precompute();
    const int nf = r.numFrames();
    run.unaryMsPerFrame = r.unaryMsTotal() / std::max(1, nf);
    core::TakeSolution sol;
    r.solve(job.params, sol);
    run.solveMsPerFrame = sol.solveMs / std::max(1, nf);
    run.labels = job.params.solver != core::SolverKind::Global;
    std::vector<bool> heldOut(t.take->numMarkers(), false);
    for (int m : setup.excludedMarkers) heldOut[m] = true;
    run.frameHeldout.assign(nf, std::nan(""));
    const core::Evaluation ev =
        core::evaluate(r, sol, t.truth.empty() ? nullptr : &t.truth, [&](int f, const Eigen::MatrixXd& mesh) {
          const Eigen::MatrixXd target = r.targetPositions(f);
          double sq = 0.0;
          int n = 0;
          for (int m = 0; m < t.take->numMarkers(); ++m) {
            if (!heldOut[m] || std::isnan(target(m, 0))) continue;
            sq += (mesh.row(r.markerVertices()[m]) - target.row(m)).squaredNorm();
            ++n;
          }
          if (n) run.frameHeldout[f] = std::sqrt(sq / n);
        });
    run.metrics = ev.metrics;
    run.heldoutDoNothing = ev.metrics.heldoutMarkerRmsDoNothing;
    run.frameFlips = ev.metrics.frameFlips;
    if (inspect) inspect(r, sol);
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  return run;
}

}  // namespace blendmap::app
