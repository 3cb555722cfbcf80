// blendmap-oracles: feasibility checks behind results/README.md's verdict on issue #4's research target.
//
// Both start from the most accurate global solve (bounded least squares over all poses, lambda_t = 0.1) on
// ICT-FaceKit + Live Link (the take of the main README: 100 markers on vertices 0-9408, 0.3 mm noise, 1% occlusion,
// head motion, millimetres, seed 1) and ask what restricting it costs, before any solver has to find anything:
//  1. sparse global: keep only the N poses that contribute most in each frame and re-solve their weights;
//  2. masked global: give every feature the k poses that contribute most on its patch, with the global weights, and
//     blend them (method.md's partition blend and the per-pose blend, consensus weights off the surface).
// Usage: blendmap-oracles [<shared data folder>]   (default ../shared/data)

#include <algorithm>
#include <cstdio>
#include <functional>
#include <numeric>
#include <set>
#include <string>

#include "core/blend/pose_set_blender.h"
#include "core/formats/livelink.h"
#include "core/formats/rig_io.h"
#include "core/metrics/metrics.h"
#include "core/retarget/global_solver.h"
#include "core/retarget/retargeter.h"
#include "core/synth/synth.h"
#include "core/util/error.h"

using namespace blendmap::core;

namespace {

double denseRatio(const Rig& rig, const Retargeter& r, const SynthResult& s,
                  const std::function<void(int, Eigen::MatrixXd&)>& meshOf) {
  MetricsAccumulator acc(rig.neutral, rig.movingVertices());
  Eigen::MatrixXd mesh;
  for (int f = 0; f < r.numFrames(); ++f) {
    meshOf(f, mesh);
    acc.addFrame(mesh, r.targetPositions(f), r.markerVertices(), {}, &s.truth[f]);
  }
  TakeMetrics m;
  acc.finish(m);
  return m.denseRms / m.denseRmsDoNothing;
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  const auto sharedRig = std::make_shared<const Rig>(loadRig(data + "/ict-facekit"));
  const Rig& rig = *sharedRig;
  const CurveBinding binding = bindLiveLink(readLiveLinkCsv(data + "/livelink/take_60fps.csv", 60.0), rig);
  SynthOptions o;
  o.markers = 100;
  o.candidates = parseVertexRanges("0-9408", rig.numVertices());
  o.noise = 0.03;
  o.occlusion = 0.01;
  o.headMotion = true;
  o.unitScale = 10.0;
  o.seed = 1;
  const SynthResult s = synthesize(rig, binding.weights, o);
  Retargeter r(sharedRig, std::make_shared<const Take>(s.take), s.map.vertices, RetargetSetup{});
  const int nf = r.numFrames(), F = r.numFeatures(), P = rig.numPoses();

  GlobalSolver global(rig, r.featureVertices(), r.costs().sigma2());
  GlobalSolveOptions go;
  go.temporal = 0.1;
  std::vector<Eigen::VectorXd> W(nf);
  Eigen::VectorXd w;
  double active = 0;
  for (int f = 0; f < nf; ++f) {
    global.solveFrame(r.featureDisplacements(f), f ? &W[f - 1] : nullptr, go, w);
    W[f] = w;
    active += countActivePoses(w, go.activeThreshold);
  }
  const double reference = denseRatio(rig, r, s, [&](int f, Eigen::MatrixXd& m) { m = rig.evaluate(W[f]); });
  std::printf("global lambda_t 0.1: dense/do-nothing %.3f, %.1f active poses/frame; target <= %.3f with <= %.1f\n",
              reference, active / nf, 1.25 * reference, 0.5 * active / nf);

  // 1. Sparse global.
  Eigen::VectorXd markerEnergy = Eigen::VectorXd::Zero(P);
  for (int p = 0; p < P; ++p)
    for (int v : r.featureVertices()) markerEnergy[p] += rig.deltas[p].row(v).squaredNorm();
  for (int N : {10, 15, 20, 23, 30}) {
    std::vector<Eigen::VectorXd> Ws(nf);
    double act = 0;
    for (int f = 0; f < nf; ++f) {
      std::vector<int> order(P);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        return W[f][a] * W[f][a] * markerEnergy[a] > W[f][b] * W[f][b] * markerEnergy[b];
      });
      Rig kept = rig;  // the dropped poses move nothing, so the re-solve cannot use them
      for (int q = N; q < P; ++q) kept.deltas[order[q]].setZero();
      GlobalSolver restricted(kept, r.featureVertices(), r.costs().sigma2());
      Eigen::VectorXd ws = W[f];
      restricted.solveFrame(r.featureDisplacements(f), f ? &Ws[f - 1] : nullptr, go, ws);
      for (int q = N; q < P; ++q) ws[order[q]] = 0.0;
      Ws[f] = ws;
      act += countActivePoses(ws, go.activeThreshold);
    }
    const double ratio = denseRatio(rig, r, s, [&](int f, Eigen::MatrixXd& m) { m = rig.evaluate(Ws[f]); });
    std::printf("sparse global, best %2d poses/frame: dense/do-nothing %.3f (%.2fx global), %.1f active\n", N, ratio,
                ratio / reference, act / nf);
  }

  // 2. Masked global.
  std::vector<Eigen::VectorXd> patchEnergy(F, Eigen::VectorXd::Zero(P));
  for (int i = 0; i < F; ++i)
    for (int j : r.costs().patch(i))
      for (int p = 0; p < P; ++p) patchEnergy[i][p] += rig.deltas[p].row(r.featureVertices()[j]).squaredNorm();
  for (SetBlendMode mode : {SetBlendMode::Partition, SetBlendMode::PerPose})
    for (int k : {2, 3, 4, 6}) {
      PoseSetBlendOptions bo;
      bo.mode = mode;
      bo.consensusOffSurface = true;
      PoseSetBlender blender(rig, r.topology(), r.blender(), r.featureVertices(), bo);
      double poses = 0;
      long flips = 0;
      std::vector<uint64_t> previous;
      std::vector<PoseSetWeights> sets(nf);
      for (int f = 0; f < nf; ++f) {
        PoseSetWeights& sw = sets[f];
        sw.k = k;
        sw.poses.resize(static_cast<size_t>(F) * k);
        sw.weights.resize(static_cast<size_t>(F) * k);
        std::set<int> used;
        std::vector<uint64_t> masks(F);
        for (int i = 0; i < F; ++i) {
          std::vector<int> order(P);
          std::iota(order.begin(), order.end(), 0);
          std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
            return W[f][a] * W[f][a] * patchEnergy[i][a] > W[f][b] * W[f][b] * patchEnergy[i][b];
          });
          std::sort(order.begin(), order.begin() + k);
          for (int q = 0; q < k; ++q) {
            sw.poses[i * k + q] = static_cast<int16_t>(order[q]);
            sw.weights[i * k + q] = static_cast<float>(W[f][order[q]]);
            if (W[f][order[q]] > go.activeThreshold) used.insert(order[q]);
          }
          masks[i] = sw.mask(i);
          if (f > 0 && masks[i] != previous[i]) ++flips;
        }
        previous = masks;
        poses += static_cast<double>(used.size());
      }
      const double ratio = denseRatio(rig, r, s, [&](int f, Eigen::MatrixXd& m) { blender.blend(sets[f], m); });
      std::printf(
          "masked global, %-9s blend, %d poses per feature: dense/do-nothing %.3f (%.2fx global), %.1f active "
          "poses/frame, %.3f flips\n",
          kSetBlendModeNames.str(mode).c_str(), k, ratio, ratio / reference, poses / nf,
          static_cast<double>(flips) / (static_cast<double>(F) * (nf - 1)));
    }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "blendmap-oracles: %s\n", e.what());
  return 1;
}
