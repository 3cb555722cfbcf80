#include "core/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "core/formats/marker_map.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"
#include "core/util/limits.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

class ProgressVisitor : public SolveVisitor {
 public:
  ProgressVisitor(const std::function<bool(double, const std::string&)>& p, double from, double to, std::string stage)
      : p_(p), from_(from), to_(to), stage_(std::move(stage)) {}
  bool frame(int, int done, int total) override {
    return !p_ || p_(from_ + (to_ - from_) * done / std::max(1, total), stage_);
  }

 private:
  const std::function<bool(double, const std::string&)>& p_;
  double from_, to_;
  std::string stage_;
};

// What a retarget holds besides the rig and take, per frame: the solution (labels and two weights per feature,
// ~60 bytes of labels.csv text each), the curves (a double and ~10 bytes of text per pose), the report's per-frame
// object (~1 kB); plus the unary cache up to its cap. An estimate to refuse hopeless jobs early, not an account.
double retargetBytes(const Rig& rig, const Take& take, const RetargetJob& job) {
  const double frames = take.numFrames(), features = take.numMarkers(), poses = rig.numPoses();
  const double labels = poses * (poses - 1) / 2;
  const double cache =
      std::min(static_cast<double>(job.setup.unaryCacheBytes), frames * features * (labels * 4.0 + 64.0));
  return frames * (features * 76.0 + poses * 18.0 + 1024.0) + cache;
}

}  // namespace

std::vector<int> holdoutMarkers(int numMarkers, int k) {
  std::vector<int> out;
  if (k <= 0) return out;
  if (k == 1) throw Error("--holdout 1 would hide every marker; use K >= 2 (5 hides every fifth)");
  for (int m = k - 1; m < numMarkers; m += k) out.push_back(m);
  return out;
}

Evaluation writeRetargetOutputs(const Retargeter& r, const TakeSolution& solution,
                                const std::vector<Eigen::MatrixXd>* truth, const std::string& outDir,
                                ReportTimings& timings, Json* reportOut, const Json* extra) {
  OutputStaging stage(outDir);
  Evaluation ev;
  stage.write("mesh.pc2", [&](std::ostream& o) {
    Pc2Header h;
    h.points = r.rig().numVertices();
    h.samples = r.numFrames();
    h.startFrame = static_cast<float>(r.take().frameNumbers.front());
    h.sampleRate = 1.0f;
    Pc2Writer writer(o, h);
    ev = evaluate(r, solution, truth, [&](int, const Eigen::MatrixXd& mesh) { writer.write(mesh); });
  });
  timings.blendMs = ev.blendMs;
  stage.write("labels.csv", labelsCsvText(r, solution));
  stage.write("curves.csv", curvesCsvText(r, ev.curves));
  Json report = reportJson(r, solution, ev, timings);
  if (extra)
    for (const auto& [key, value] : extra->asObject()) report.set(key, value);
  stage.write("report.json", report.dump());
  stage.commit();
  if (reportOut) *reportOut = std::move(report);
  return ev;
}

RetargetResult runRetargetJob(const RetargetJob& job) {
  auto tStart = Clock::now();
  RetargetResult result;
  auto progress = [&](double x, const std::string& stage) {
    if (job.progress && !job.progress(x, stage)) throw Cancelled();
  };
  // Validate what can be checked before any heavy work, so a typo costs nothing.
  if (!std::isfinite(job.params.ks) || !std::isfinite(job.params.kt) || job.params.ks < 0 || job.params.kt < 0)
    throw Error("--ks and --kt must be finite and non-negative");
  if (job.params.ks > 1e6 || job.params.kt > 1e6)
    throw Error("--ks/--kt above 1e6 make the data term irrelevant; costs are normalised, try 0.01 .. 10");
  if (job.params.bp.maxSweeps < 1 || job.params.bp.maxSweeps > 10000)
    throw Error("--max-sweeps must be between 1 and 10000");
  if (!(job.params.bp.damping >= 0.0 && job.params.bp.damping < 1.0)) throw Error("--damping must be in [0, 1)");
  if (job.holdout < 0) throw Error("--holdout must be 0 (off) or at least 2");
  if (!job.outDir.empty()) {
    std::error_code ec;
    std::filesystem::path out(job.outDir);
    if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
      throw Error(job.outDir + ": exists and is not a folder; choose another --out");
    if (!std::filesystem::is_directory(std::filesystem::absolute(out).parent_path(), ec))
      throw Error(job.outDir + ": its parent folder does not exist");
  }

  progress(0.0, "loading rig");
  RigLoadOptions rigOptions;
  rigOptions.limits = job.limits;
  rigOptions.progress = [&](int done, int total) {
    return !job.progress || job.progress(0.3 * done / total, "loading rig");
  };
  auto rig = job.rig ? job.rig : std::make_shared<const Rig>(loadRigCached(job.rigPath, rigOptions, job.rigCache));
  progress(0.3, "loading take");
  TakeLoadOptions takeOptions;
  takeOptions.fps = job.fps;
  takeOptions.limits = job.limits;
  auto take = std::make_shared<const Take>(loadTake(job.takePath, takeOptions));
  const int nv = rig->numVertices();
  MarkerMap map;
  if (!job.mapPath.empty()) map = readMarkerMap(job.mapPath, nv, &rig->neutral);
  std::vector<int> vertices = resolveMarkerVertices(*take, job.mapPath.empty() ? nullptr : &map, nv);
  std::vector<Eigen::MatrixXd> truth;
  if (!job.truthPath.empty()) {
    truth = readPc2(job.truthPath, nullptr, job.limits);
    checkTruth(truth, nv, take->numFrames(), job.truthPath);
  }
  result.timings.loadMs = msSince(tStart);

  checkMemoryLimit(retargetBytes(*rig, *take, job), job.limits, job.takePath,
                   "retargeting this take (" + std::to_string(take->numFrames()) + " frames x " +
                       std::to_string(take->numMarkers()) + " markers on " + std::to_string(rig->numPoses()) +
                       " poses: solution, labels.csv and report)");
  progress(0.35, "setting up");
  auto t0 = Clock::now();
  RetargetSetup setup = job.setup;
  for (int m : holdoutMarkers(take->numMarkers(), job.holdout)) setup.excludedMarkers.push_back(m);
  Retargeter retargeter(rig, take, std::move(vertices), setup);
  result.timings.setupMs = msSince(t0);
  SolveParams params = job.params;
  if (!job.constraintsPath.empty()) {
    std::vector<std::string> names;
    for (int m : retargeter.featureMarkers()) names.push_back(take->markerNames[m]);
    params.constraints = std::make_shared<const LabelConstraints>(
        parseLabelConstraints(readTextFile(job.constraintsPath, "constraints"), job.constraintsPath, names,
                              take->frameNumbers, rig->poseNames));
  }

  ProgressVisitor unaryProgress(job.progress, 0.4, 0.6, "unary costs");
  t0 = Clock::now();
  if (job.params.solver != SolverKind::Global) retargeter.precompute(&unaryProgress);  // global needs no unaries
  result.timings.unaryMs = msSince(t0);
  ProgressVisitor solveProgress(job.progress, 0.6, 0.85, "solving");
  retargeter.solve(params, result.solution, &solveProgress);
  // Frames the cache could not hold were recomputed inside the solve; count them as unary time.
  result.timings.unaryMs += result.solution.unaryMs;
  result.timings.solveMs = result.solution.solveMs;

  progress(0.85, "writing");
  // The marker map as report.json states it: which file, and for a map by position how far markers snapped.
  Json extra = Json::object();
  if (params.constraints) {
    // What the artist pinned, so nobody mistakes a constrained result for the solver's own choice.
    Json c = Json::object();
    c.set("source", params.constraints->source);
    Json items = Json::array();
    for (const LabelConstraint& k : params.constraints->items) items.push(k.description);
    c.set("items", items);
    extra.set("constraints", c);
  }
  if (job.reportExtra.isObject())
    for (const auto& [key, value] : job.reportExtra.asObject()) extra.set(key, value);
  if (!job.mapPath.empty()) {
    Json m = Json::object();
    m.set("source", map.source);
    m.set("markers", map.markers.size());
    m.set("by_position", map.byPosition);
    if (map.byPosition && !map.snapDistance.empty()) {
      std::vector<double> d = map.snapDistance;
      const auto worst = std::max_element(d.begin(), d.end());
      m.set("snap_distance_max", *worst);
      m.set("snap_distance_max_marker", map.markers[static_cast<size_t>(worst - d.begin())]);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
      m.set("snap_distance_median", d[d.size() / 2]);
    }
    extra.set("map", m);
  }
  if (!job.outDir.empty()) {
    result.timings.totalMs = msSince(tStart);
    result.evaluation = writeRetargetOutputs(retargeter, result.solution, truth.empty() ? nullptr : &truth, job.outDir,
                                             result.timings, &result.report, &extra);
    result.written = {"labels.csv", "curves.csv", "mesh.pc2", "report.json"};
  } else {
    result.evaluation = evaluate(retargeter, result.solution, truth.empty() ? nullptr : &truth);
    result.timings.blendMs = result.evaluation.blendMs;
    result.timings.totalMs = msSince(tStart);
    result.report = reportJson(retargeter, result.solution, result.evaluation, result.timings);
    for (const auto& [key, value] : extra.asObject()) result.report.set(key, value);
  }
  result.summary = summaryText(retargeter, result.solution, result.evaluation, result.timings);
  if (const Json* m = extra.find("map"); m && m->find("snap_distance_max")) {
    // Which markers snapped how far, so a point off the surface (a map for another face) is seen at once.
    result.summary += "  map     " + std::to_string(map.markers.size()) + " markers by position, snapped to the " +
                      "nearest vertex: median " + fmt("%.3g", m->find("snap_distance_median")->asNumber()) +
                      ", largest " + fmt("%.3g", m->find("snap_distance_max")->asNumber()) + " rig units (" +
                      m->find("snap_distance_max_marker")->asString() + ")\n";
  }
  progress(1.0, "done");
  return result;
}

}  // namespace blendmap::core
