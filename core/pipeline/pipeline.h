#pragma once
// One call from files to a written result: what `blendmap retarget` runs, and what scripts call.
//
//   RetargetJob job; job.rigPath = ...; job.takePath = ...; job.outDir = "out";
//   RetargetResult r = runRetargetJob(job);
//
// Outputs are staged and moved into place only when every file is complete (util/atomic_file.h).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/formats/rig_cache.h"
#include "core/pipeline/evaluation.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/retarget/retargeter.h"
#include "core/util/limits.h"

namespace blendmap::core {

struct RetargetJob {
  std::string rigPath;  ///< rig folder or rig.json
  /// The rig already loaded from rigPath (a batch shares one load among its takes); null: loaded here.
  std::shared_ptr<const Rig> rig;
  /// Where a rig loaded here is cached (formats/rig_cache.h); an empty folder: no cache.
  RigCacheOptions rigCache;
  std::string takePath;   ///< CSV, TRC or another registered take format
  std::string mapPath;    ///< marker map CSV (empty: markers named v<index>)
  std::string truthPath;  ///< optional truth PC2 (dense RMS, jitter)
  /// Optional artist constraints JSON (model/label_constraints.h), read once the features are known.
  std::string constraintsPath;
  std::string outDir;  ///< output folder (empty: solve and report only)
  double fps = 60.0;   ///< frame rate to assume when the take does not say
  /// Frame span and memory bounds for the take, rig and truth and for the solution and outputs, checked before
  /// each is allocated (util/limits.h; `--max-frames`, `--max-memory`).
  ReadLimits limits;
  /// Hide every K-th marker (1-based K-th, 2K-th, ...) from the solve and report held-out marker RMS (0 = off).
  int holdout = 0;
  RetargetSetup setup;
  SolveParams params;
  /// Members added to report.json's top level (an object, or null for none), e.g. batch's input hash.
  Json reportExtra;
  /// Progress over the whole job, 0..1, with a stage name; return false to cancel.
  std::function<bool(double, const std::string&)> progress;
};

struct RetargetResult {
  TakeSolution solution;
  Evaluation evaluation;
  ReportTimings timings;
  Json report;
  std::string summary;
  std::vector<std::string> written;  ///< files written, relative to outDir
};

RetargetResult runRetargetJob(const RetargetJob& job);

/// Writes labels.csv, curves.csv, mesh.pc2 and report.json for a solved take, atomically, into outDir.
/// Returns the evaluation (metrics and curves) computed on the way. `timings` gets blendMs filled in. The members of
/// `extra` (an object, e.g. the marker map's "map") are added to report.json's top level.
Evaluation writeRetargetOutputs(const Retargeter& r, const TakeSolution& solution,
                                const std::vector<Eigen::MatrixXd>* truth, const std::string& outDir,
                                ReportTimings& timings, Json* reportOut = nullptr, const Json* extra = nullptr);

/// Marker indices hidden by `holdout` K (every K-th marker, 1-based).
std::vector<int> holdoutMarkers(int numMarkers, int k);

}  // namespace blendmap::core
