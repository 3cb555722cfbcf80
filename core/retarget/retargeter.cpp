#include "core/retarget/retargeter.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/util/error.h"

namespace blendmap::core {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

std::string solverName(SolverKind kind) {
  switch (kind) {
    case SolverKind::Independent:
      return "independent";
    case SolverKind::Bp:
      return "bp";
    case SolverKind::Global:
      return "global";
    case SolverKind::PoseSets:
      return "sets";
  }
  return "?";
}

SolverKind parseSolverKind(const std::string& name) {
  if (name == "bp") return SolverKind::Bp;
  if (name == "independent") return SolverKind::Independent;
  if (name == "global") return SolverKind::Global;
  if (name == "sets") return SolverKind::PoseSets;
  throw Error("unknown solver '" + name + "' (use bp, independent, global or sets)");
}

int TakeSolution::numSolved() const {
  int n = 0;
  for (const auto& f : frames) n += f.solved ? 1 : 0;
  return n;
}

size_t FrameCosts::bytes() const {
  size_t b = unary.size() * sizeof(float) + static_cast<size_t>(projection.b.size()) * sizeof(float);
  for (const auto& g : projection.partialGrams) b += static_cast<size_t>(g.size()) * sizeof(float);
  return b + projection.c.size() * sizeof(float) + projection.present.size() * 2 * sizeof(int);
}

Retargeter::Retargeter(const Rig& rig, const Take& take, std::vector<int> markerVertices, const RetargetSetup& setup)
    : rig_(rig), take_(take), setup_(setup), markerVertices_(std::move(markerVertices)) {
  if (static_cast<int>(markerVertices_.size()) != take.numMarkers())
    throw Error("internal: one rig vertex per take marker is needed");
  std::vector<bool> excluded(take.numMarkers(), false);
  for (int m : setup.excludedMarkers)
    if (m >= 0 && m < take.numMarkers()) excluded[m] = true;
  for (int m = 0; m < take.numMarkers(); ++m)
    if (!excluded[m]) {
      featureMarkers_.push_back(m);
      featureVertices_.push_back(markerVertices_[m]);
    }
  if (featureMarkers_.size() < 2) throw Error(take.source + ": retargeting needs at least two markers as features");
  AlignmentOptions align = setup.alignment;
  align.excluded.insert(align.excluded.end(), setup.excludedMarkers.begin(), setup.excludedMarkers.end());
  alignment_ = alignTake(take, rig, markerVertices_, align);
  topology_ = buildMeshTopology(rig);
  graph_ = buildFeatureGraph(rig, topology_, featureVertices_, setup.graph);
  costs_ = std::make_unique<PatchCostModel>(rig, featureVertices_, graph_, setup.cost);
  blender_ = std::make_unique<Blender>(rig, topology_, featureVertices_, setup.blend);
  global_ = std::make_unique<GlobalSolver>(rig, featureVertices_, costs_->sigma2());
  poseSets_ = std::make_unique<PoseSetSolver>(*costs_, graph_);
  movingVertices_ = rig.movingVertices();
  setBlender_ = std::make_unique<PoseSetBlender>(rig, topology_, *blender_, featureVertices_, setup.poseBlend);
  refit_ = std::make_unique<BlendRefit>(rig, *setBlender_, graph_, featureVertices_, costs_->sigma2());
  cache_.resize(take.numFrames());
  lruAt_.resize(take.numFrames());
}

Eigen::MatrixXd Retargeter::featureDisplacements(int frame) const {
  const Eigen::MatrixXd& D = alignment_.displacement[frame];
  Eigen::MatrixXd out(numFeatures(), 3);
  for (int i = 0; i < numFeatures(); ++i) out.row(i) = D.row(featureMarkers_[i]);
  return out;
}

Eigen::MatrixXd Retargeter::targetPositions(int frame) const {
  const Eigen::MatrixXd& D = alignment_.displacement[frame];
  Eigen::MatrixXd out(D.rows(), 3);
  for (int m = 0; m < D.rows(); ++m) out.row(m) = rig_.neutral.row(markerVertices_[m]) + D.row(m);
  return out;
}

int Retargeter::threadCount() const {
  const int t = setup_.threads > 0 ? setup_.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(t, 1, 64);
}

std::shared_ptr<const FrameCosts> Retargeter::frameCosts(int frame) {
  // One frame of a large feature set is worth splitting over features (precompute splits over frames instead).
  return frameCosts(frame, numFeatures() >= kAutoThreadFeatures ? threadCount() : 1);
}

std::shared_ptr<const FrameCosts> Retargeter::frameCosts(int frame, int threads) {
  {
    std::lock_guard<std::mutex> lock(cacheMutex_);
    if (cache_[frame]) {
      lru_.splice(lru_.begin(), lru_, lruAt_[frame]);
      return cache_[frame];
    }
    if (oversizedFrame_ == frame) return oversized_;
  }
  auto t0 = Clock::now();
  auto costs = std::make_shared<FrameCosts>();
  {
    // Reuse an evicted frame's buffer: a fresh 60 MB allocation per dense frame costs more in page faults and
    // zeroing than computing the costs (measured: 200 against 26 ms per frame on ICT-FaceKit's 9,409 features).
    std::lock_guard<std::mutex> lock(cacheMutex_);
    if (!spareUnary_.empty()) {
      costs->unary = std::move(spareUnary_.back());
      spareUnary_.pop_back();
    }
  }
  costs->projection = costs_->project(featureDisplacements(frame));
  costs->unary.resize(static_cast<size_t>(numFeatures()) * labels().size());
  costs_->unary(costs->projection, costs->unary.data(), threads);
  const double ms = msSince(t0);
  std::lock_guard<std::mutex> lock(cacheMutex_);
  unaryMs_ += ms;
  ++unaryFrames_;
  if (cache_[frame]) {  // another thread won the race; keep one copy
    lru_.splice(lru_.begin(), lru_, lruAt_[frame]);
    return cache_[frame];
  }
  const size_t bytes = costs->bytes();
  if (bytes > setup_.unaryCacheBytes) {
    recycle(oversized_);
    oversized_ = costs;
    oversizedFrame_ = frame;
    return costs;
  }
  while (cachedBytes_ + bytes > setup_.unaryCacheBytes && !lru_.empty()) {
    const int old = lru_.back();
    lru_.pop_back();
    cachedBytes_ -= cache_[old]->bytes();
    recycle(cache_[old]);
    ++evictions_;
  }
  cache_[frame] = costs;
  lru_.push_front(frame);
  lruAt_[frame] = lru_.begin();
  cachedBytes_ += bytes;
  return costs;
}

void Retargeter::recycle(std::shared_ptr<const FrameCosts>& costs) {
  // Only a buffer nobody else holds: copies are handed out under cacheMutex_ (held here), so a count of one cannot
  // grow behind our back.
  if (costs && costs.use_count() == 1 && spareUnary_.size() < 2)
    spareUnary_.push_back(std::move(const_cast<FrameCosts&>(*costs).unary));
  costs.reset();
}

bool Retargeter::isCached(int frame) const {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  return static_cast<bool>(cache_[frame]);
}

long Retargeter::cacheEvictions() const {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  return evictions_;
}

void Retargeter::precompute(SolveVisitor* visitor) {
  const int threads = threadCount();
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> cancelled{false}, full{false};
  const int nf = numFrames();
  auto work = [&](bool reporter) {
    while (!cancelled && !full) {
      const int f = next++;
      if (f >= nf) return;
      const size_t bytes = frameCosts(f, 1)->bytes();
      // Past the cap, computing more would only evict what we just computed.
      if (cachedBytes() + bytes > setup_.unaryCacheBytes) full = true;
      const int d = ++done;
      if (reporter && visitor && !visitor->frame(f, d, nf)) cancelled = true;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (cancelled) throw Cancelled();
}

double Retargeter::unaryMsTotal() const {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  return unaryMs_;
}
int Retargeter::unaryFramesComputed() const {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  return unaryFrames_;
}
size_t Retargeter::cachedBytes() const {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  return cachedBytes_;
}

std::unique_ptr<BpSolver> Retargeter::makeBpSolver(const BpOptions& options) const {
  return std::make_unique<BpSolver>(labels(), graph_, options);
}

void Retargeter::computeWeights(int frame, const FrameCosts& costs, const FrameSolution* previous,
                                FrameSolution& out) const {
  (void)frame;
  const int nf = numFeatures();
  auto& w = out.weights;
  w.wa.resize(nf);
  w.wb.resize(nf);
  for (int i = 0; i < nf; ++i) {
    if (costs.projection.present[i] == 0 && previous && previous->solved &&
        previous->weights.labels[i] == w.labels[i]) {
      // Nothing observed in the patch this frame: hold the last weights rather than snapping to neutral.
      w.wa[i] = previous->weights.wa[i];
      w.wb[i] = previous->weights.wb[i];
      continue;
    }
    PairFit<float> f = costs_->fit(costs.projection, i, w.labels[i]);
    w.wa[i] = f.wa;
    w.wb[i] = f.wb;
  }
}

FrameSolution Retargeter::solveFrame(int frame, const FrameSolution* previous, const SolveParams& params, BpSolver* bp,
                                     SolveVisitor* visitor) {
  if (!(params.ks >= 0.0) || !(params.kt >= 0.0) || !std::isfinite(params.ks) || !std::isfinite(params.kt))
    throw Error("k_s and k_t must be finite and non-negative (got " + std::to_string(params.ks) + ", " +
                std::to_string(params.kt) + ")");
  if (params.solver == SolverKind::Global) return solveGlobalFrame(frame, previous, params);
  if (params.solver == SolverKind::PoseSets) return solvePoseSetFrame(frame, previous, params, visitor);
  auto costs = frameCosts(frame);
  FrameSolution out;
  static const std::vector<int> none;
  const std::vector<int>& prevLabels = (previous && previous->solved) ? previous->weights.labels : none;
  if (params.solver == SolverKind::Independent) {
    solveIndependent(costs->unary.data(), numFeatures(), labels().size(), out.weights.labels);
    out.stats.converged = true;
  } else {
    std::unique_ptr<BpSolver> local;
    if (!bp) {
      local = makeBpSolver(params.bp);
      bp = local.get();
    }
    bp->setOptions(params.bp);
    out.stats =
        bp->solveFrame(costs->unary.data(), prevLabels, params.ks, params.kt, out.weights.labels, visitor, frame);
  }
  computeWeights(frame, *costs, previous, out);
  if (params.refit.enabled) {
    // The pairs stay; only their weights are re-solved so that the blend fits the markers.
    PoseSetWeights sets = poseSetsFromPairs(labels(), out.weights);
    const PoseSetWeights prevSets = previous && previous->solved && !previous->weights.labels.empty()
                                        ? poseSetsFromPairs(labels(), previous->weights)
                                        : PoseSetWeights{};
    refit_->refit(featureDisplacements(frame), sets, params.refit, prevSets.empty() ? nullptr : &prevSets);
    for (int i = 0; i < numFeatures(); ++i) {
      out.weights.wa[i] = sets.weights[2 * i];
      out.weights.wb[i] = sets.weights[2 * i + 1];
    }
  }
  out.energy = frameEnergy(labels(), graph_, costs->unary.data(), out.weights.labels, prevLabels, params.ks, params.kt);
  out.solved = true;
  return out;
}

void Retargeter::solve(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor) {
  out.params = params;
  out.frames.assign(numFrames(), FrameSolution{});
  out.unaryMs = 0.0;
  out.solveMs = 0.0;
  std::unique_ptr<BpSolver> bp = makeBpSolver(params.bp);
  for (int f = 0; f < numFrames(); ++f) {
    if (params.solver != SolverKind::Global) {  // the global solve needs no unary costs
      const double unaryBefore = unaryMsTotal();
      frameCosts(f);
      out.unaryMs += unaryMsTotal() - unaryBefore;
    }
    auto t0 = Clock::now();
    out.frames[f] = solveFrame(f, f > 0 ? &out.frames[f - 1] : nullptr, params, bp.get(), visitor);
    out.solveMs += msSince(t0);
    if (visitor && !visitor->frame(f, f + 1, numFrames())) throw Cancelled();
  }
}

TakeSolution Retargeter::solve(const SolveParams& params, SolveVisitor* visitor) {
  TakeSolution out;
  solve(params, out, visitor);
  return out;
}

Eigen::MatrixXd Retargeter::blendFrame(const FrameSolution& frame) const {
  Eigen::MatrixXd out;
  blendFrame(frame, out);
  return out;
}

void Retargeter::blendFrame(const FrameSolution& frame, Eigen::MatrixXd& out) const {
  if (frame.globalWeights.size() > 0) {
    out = rig_.evaluate(frame.globalWeights);
    return;
  }
  if (!frame.sets.empty()) {
    setBlender_->blend(frame.sets, out);
    return;
  }
  if (!setup_.poseBlend.isDefault()) {
    setBlender_->blend(poseSetsFromPairs(labels(), frame.weights), out);
    return;
  }
  blender_->blend(labels(), frame.weights, out);
}

Eigen::VectorXd Retargeter::poseCurves(const FrameSolution& frame) const {
  if (frame.globalWeights.size() > 0) return frame.globalWeights;
  if (!frame.sets.empty()) return setBlender_->meanPoseWeights(frame.sets, movingVertices_);
  if (!setup_.poseBlend.isDefault())
    return setBlender_->meanPoseWeights(poseSetsFromPairs(labels(), frame.weights), movingVertices_);
  return blender_->meanPoseWeights(labels(), frame.weights);
}

FrameSolution Retargeter::solvePoseSetFrame(int frame, const FrameSolution* previous, const SolveParams& params,
                                            SolveVisitor* visitor) {
  auto costs = frameCosts(frame);  // the projection is shared with the pair solvers' cache
  std::vector<uint64_t> prev;
  if (previous && previous->solved && previous->sets.k == params.sets.setSize) {
    prev.resize(numFeatures());
    for (int i = 0; i < numFeatures(); ++i) prev[i] = previous->sets.mask(i);
  }
  const SetFrameCosts setCosts = poseSets_->frameCosts(costs->projection, prev, params.sets);
  FrameSolution out;
  double energy = 0.0;
  out.sets = poseSets_->solve(setCosts, prev, params.ks, params.kt, params.bp, &out.stats, &energy, visitor, frame);
  const int nf = numFeatures(), k = out.sets.k;
  for (int i = 0; i < nf; ++i) {
    if (costs->projection.present[i] != 0 || !previous || !previous->solved || prev.empty() ||
        previous->sets.mask(i) != out.sets.mask(i))
      continue;
    // Nothing observed in the patch this frame: hold the last weights rather than snapping to neutral.
    for (int q = 0; q < k; ++q)
      out.sets.weights[static_cast<size_t>(i) * k + q] = previous->sets.weights[static_cast<size_t>(i) * k + q];
  }
  if (params.refit.enabled)
    refit_->refit(featureDisplacements(frame), out.sets, params.refit,
                  previous && previous->solved && !previous->sets.empty() ? &previous->sets : nullptr);
  out.weights = dominantPairs(labels(), out.sets);
  out.energy.unary = energy;  // the whole set energy (unary + temporal + spatial) is reported as one number
  out.solved = true;
  return out;
}

FrameSolution Retargeter::solveGlobalFrame(int frame, const FrameSolution* previous, const SolveParams& params) const {
  FrameSolution out;
  const Eigen::VectorXd* prev = previous && previous->solved && previous->globalWeights.size() == rig_.numPoses()
                                    ? &previous->globalWeights
                                    : nullptr;
  Eigen::VectorXd w;
  if (prev) w = *prev;
  double data = 0.0, temporal = 0.0;
  const BoundedQpStats qp = global_->solveFrame(featureDisplacements(frame), prev, params.global, w, &data, &temporal);
  out.globalWeights = w;
  out.stats.sweeps = qp.iterations;
  out.stats.converged = qp.converged;
  out.energy.unary = data;
  out.energy.temporal = temporal;
  // Each feature's two most contributing poses, for displays that show pose pairs.
  const int nf = numFeatures(), np = rig_.numPoses();
  out.weights.labels.resize(nf);
  out.weights.wa.resize(nf);
  out.weights.wb.resize(nf);
  for (int i = 0; i < nf; ++i) {
    const int v = featureVertices_[i];
    int best = 0, second = 1;
    double cBest = -1.0, cSecond = -1.0;
    for (int p = 0; p < np; ++p) {
      const double c = w[p] * rig_.deltas[p].row(v).norm();
      if (c > cBest) {
        second = best, cSecond = cBest;
        best = p, cBest = c;
      } else if (c > cSecond) {
        second = p, cSecond = c;
      }
    }
    if (best == second) second = best == 0 ? 1 : 0;
    const int a = std::min(best, second), b = std::max(best, second);
    out.weights.labels[i] = labels().index(a, b);
    out.weights.wa[i] = static_cast<float>(w[a]);
    out.weights.wb[i] = static_cast<float>(w[b]);
  }
  out.solved = true;
  return out;
}

}  // namespace blendmap::core
