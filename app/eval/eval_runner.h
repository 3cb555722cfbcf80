#pragma once
// The engine behind `blendmap eval`: one variant (a solver and its options, written exactly as `blendmap retarget`
// options) solved on one take, in process, with every metric and the per-frame series the plots need.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/metrics/metrics.h"
#include "core/pipeline/pipeline.h"

namespace blendmap::app {

/// A take to evaluate on, with what every variant gets on it.
struct EvalTake {
  std::string name;                        ///< file-name friendly, e.g. "ict_livelink"
  std::string title;                       ///< for tables, e.g. "ICT-FaceKit + Live Link (synthetic markers, truth)"
  std::shared_ptr<const core::Take> take;  ///< shared by every variant's Retargeter
  std::vector<int> vertices;               ///< rig vertex of each take marker
  std::vector<Eigen::MatrixXd> truth;      ///< per frame truth mesh, or empty
  std::string baseOptions;                 ///< retarget options applied before the variant's (e.g. "--holdout 5")
};

/// One configuration: a name, the family it belongs to in plots, and its retarget options.
struct EvalVariant {
  std::string name;     ///< unique within a run, e.g. "bp k=0.1"
  std::string family;   ///< plotted as one line as the sweep parameter varies, e.g. "bp"
  std::string options;  ///< e.g. "--solver bp --ks 0.1 --kt 0.1"
  double sweep = 0.0;   ///< the swept parameter's value (k_s = k_t, or lambda_t for global)
};

/// What a run produced.
struct EvalRun {
  EvalVariant variant;
  std::string take;
  core::TakeMetrics metrics;
  bool labels = true;            ///< false for the global solve (no pose sets: flips are "-")
  double solveMsPerFrame = 0.0;  ///< solver time (unaries excluded), ms per frame
  double unaryMsPerFrame = 0.0;
  std::vector<double> frameHeldout;  ///< per frame held-out marker RMS (NaN where none present)
  double heldoutDoNothing = 0.0;     ///< held-out marker RMS of the neutral mesh (the do-nothing reference)
  std::vector<int> frameFlips;       ///< per frame label changes
  std::string error;                 ///< non-empty when the run failed (the table says so)
};

/// Called after the solve with the retargeter and solution (renders pose-set colourings); may be empty.
using EvalInspect = std::function<void(const core::Retargeter&, const core::TakeSolution&)>;

/// Parses `options` like the retarget command line into a job (setup, params, holdout).
core::RetargetJob parseVariantOptions(const std::string& options);

/// Solves one variant on one take. Errors are caught into EvalRun::error.
EvalRun runEvalVariant(const std::shared_ptr<const core::Rig>& rig, const EvalTake& take, const EvalVariant& variant,
                       const EvalInspect& inspect = {});

}  // namespace blendmap::app
