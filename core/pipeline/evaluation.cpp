#include "core/pipeline/evaluation.h"

#include <chrono>
#include <cmath>

#include "core/metrics/pose_set_metrics.h"
#include "core/pipeline/rig_curve_fit.h"
#include "core/util/error.h"

namespace blendmap::core {

void checkTruth(const std::vector<Eigen::MatrixXd>& truth, int numVertices, int numFrames, const std::string& source) {
  if (truth.empty()) throw Error(source + ": the truth cache has no frames");
  if (truth[0].rows() != numVertices)
    throw Error(source + ": the truth cache has " + std::to_string(truth[0].rows()) + " points but the rig has " +
                std::to_string(numVertices) + " vertices (a truth for another rig?)");
  if (static_cast<int>(truth.size()) != numFrames)
    throw Error(source + ": the truth cache has " + std::to_string(truth.size()) + " frames but the take has " +
                std::to_string(numFrames) + " (a truth for another take?)");
}

Evaluation evaluate(const Retargeter& r, const TakeSolution& solution, const std::vector<Eigen::MatrixXd>* truth,
                    const std::function<void(int, const Eigen::MatrixXd&)>& onMesh) {
  Evaluation ev;
  const Rig& rig = r.rig();
  const int nf = r.numFrames();
  if (truth) checkTruth(*truth, rig.numVertices(), nf, "truth");
  std::vector<bool> heldOut(r.take().numMarkers(), true);
  for (int m : r.featureMarkers()) heldOut[m] = false;
  MetricsAccumulator acc(rig.neutral, rig.movingVertices());
  const std::vector<int> moving = rig.movingVertices();
  const RigCurveFit curveFit(rig, moving);
  ev.curves.setZero(nf, rig.numPoses());
  ev.meanWeights.setZero(nf, rig.numPoses());
  Eigen::VectorXd curve;  // warm start: the previous frame's rig curves
  double curveSumSquares = 0.0;
  std::vector<std::vector<int>> labels;
  std::vector<std::vector<uint64_t>> masks;  // pose-set solvers
  labels.reserve(nf);
  const bool global = solution.params.solver == SolverKind::Global;
  const int np = rig.numPoses();
  std::vector<char> active(np);
  double activeSum = 0.0;
  ev.metrics.frameActivePoses.assign(nf, 0);
  Eigen::MatrixXd mesh;
  double ms = 0.0;
  for (int f = 0; f < nf; ++f) {
    const FrameSolution& fs = solution.frames[f];
    if (!fs.solved()) throw Error("internal: evaluating a take with unsolved frames");
    auto t0 = std::chrono::steady_clock::now();
    r.blendFrame(fs, mesh);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    acc.addFrame(mesh, r.targetPositions(f), r.markerVertices(), heldOut, truth ? &(*truth)[f] : nullptr);
    ev.meanWeights.row(f) = r.poseCurves(fs).transpose();
    if (const GlobalFrame* g = std::get_if<GlobalFrame>(&fs)) {
      curve = g->weights;  // the solved weights are a plain blendshape sum already
      curveSumSquares += curveFit.residual(mesh, curve).sumSquares;
    } else {
      curveSumSquares += curveFit.fit(mesh, curve).sumSquares;
    }
    ev.curves.row(f) = curve.transpose();
    std::fill(active.begin(), active.end(), 0);
    if (const GlobalFrame* g = std::get_if<GlobalFrame>(&fs)) {
      for (int p = 0; p < np; ++p) active[p] = g->weights[p] > kActivePoseWeight;
    } else if (const PoseSetFrame* ps = std::get_if<PoseSetFrame>(&fs)) {
      const PoseSetWeights& sets = ps->sets;
      for (size_t j = 0; j < sets.poses.size(); ++j)
        if (sets.weights[j] > kActivePoseWeight) active[sets.poses[j]] = 1;
      std::vector<uint64_t> m(sets.numFeatures());
      for (size_t i = 0; i < m.size(); ++i) m[i] = sets.mask(static_cast<int>(i));
      masks.push_back(std::move(m));
    } else {
      const FeatureWeights& w = fs.pairs();
      for (size_t i = 0; i < w.labels.size(); ++i) {
        const int l = w.labels[i];
        if (w.wa[i] > kActivePoseWeight) active[r.labels().poseA(l)] = 1;
        if (w.wb[i] > kActivePoseWeight) active[r.labels().poseB(l)] = 1;
      }
    }
    int count = 0;
    for (char a : active) count += a;
    ev.metrics.frameActivePoses[f] = count;
    activeSum += count;
    if (!global) labels.push_back(fs.pairs().labels);
    if (onMesh) onMesh(f, mesh);
  }
  acc.finish(ev.metrics);
  const double curveSamples = static_cast<double>(nf) * static_cast<double>(moving.size());
  ev.curveFitRms = curveSamples > 0 ? std::sqrt(curveSumSquares / curveSamples) : 0.0;
  // Labels, flips and pose sets do not apply to the global solve: those metrics stay kNone.
  if (!masks.empty() && static_cast<int>(masks.size()) == nf)
    poseSetMetrics(masks, r.graph(), ev.metrics);
  else if (!global)
    labelMetrics(labels, r.graph(), r.labels(), ev.metrics);
  ev.metrics.activePosesPerFrame = nf ? activeSum / nf : TakeMetrics::kNone;
  ev.blendMs = ms;
  return ev;
}

}  // namespace blendmap::core
