#include "core/retarget/evaluation.h"

#include <chrono>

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
  ev.curves.setZero(nf, rig.numPoses());
  std::vector<std::vector<int>> labels;
  labels.reserve(nf);
  Eigen::MatrixXd mesh;
  double ms = 0.0;
  for (int f = 0; f < nf; ++f) {
    const FrameSolution& fs = solution.frames[f];
    if (!fs.solved) throw Error("internal: evaluating a take with unsolved frames");
    auto t0 = std::chrono::steady_clock::now();
    r.blender().blend(r.labels(), fs.weights, mesh);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    acc.addFrame(mesh, r.targetPositions(f), r.markerVertices(), heldOut, truth ? &(*truth)[f] : nullptr);
    ev.curves.row(f) = r.blender().meanPoseWeights(r.labels(), fs.weights).transpose();
    labels.push_back(fs.weights.labels);
    if (onMesh) onMesh(f, mesh);
  }
  acc.finish(ev.metrics);
  labelMetrics(labels, r.graph(), r.labels(), ev.metrics);
  ev.blendMs = ms;
  return ev;
}

}  // namespace blendmap::core
