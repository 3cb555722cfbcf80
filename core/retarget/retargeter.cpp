#include "core/retarget/retargeter.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "core/util/error.h"
#include "core/util/overloaded.h"
#include "core/util/parallel_for.h"

namespace blendmap::core {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

int TakeSolution::numSolved() const {
  int n = 0;
  for (const auto& f : frames) n += f.solved() ? 1 : 0;
  return n;
}

Retargeter::Retargeter(std::shared_ptr<const Rig> rigPtr, std::shared_ptr<const Take> takePtr,
                       std::vector<int> markerVertices, const RetargetSetup& setup)
    : rig_(std::move(rigPtr)),
      take_(std::move(takePtr)),
      setup_(setup),
      markerVertices_(std::move(markerVertices)),
      cache_(take_ ? take_->numFrames() : 0, setup.unaryCacheBytes) {
  if (!rig_ || !take_) throw Error("internal: a Retargeter needs a rig and a take");
  const Rig& rig = *rig_;
  const Take& take = *take_;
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
  takeSigma2_ = takeMotionSigma2(alignment_.displacement, featureMarkers_, graph_);
  costs_ = std::make_unique<PatchCostModel>(rig, featureVertices_, graph_, setup.cost, takeSigma2_);
  blender_ = std::make_unique<Blender>(rig, topology_, featureVertices_, setup.blend);
  movingVertices_ = rig.movingVertices();
}

const GlobalSolver& Retargeter::globalSolver() const {
  return global_.get([&] { return std::make_unique<GlobalSolver>(*rig_, featureVertices_, costs_->sigma2()); });
}

const PoseSetSolver& Retargeter::poseSetSolver() const {
  return poseSets_.get([&] { return std::make_unique<PoseSetSolver>(*costs_, graph_); });
}

const PoseSetBlender& Retargeter::poseSetBlender() const {
  return setBlender_.get([&] {
    return std::make_unique<PoseSetBlender>(*rig_, topology_, *blender_, featureVertices_, setup_.poseBlend);
  });
}

const BlendRefit& Retargeter::blendRefit() const {
  return refit_.get([&] {
    return std::make_unique<BlendRefit>(*rig_, poseSetBlender(), graph_, featureVertices_, costs_->sigma2());
  });
}

std::shared_ptr<const GlobalRegularisationResult> Retargeter::globalRegularisation(const GlobalSolveOptions& options,
                                                                                   SolveVisitor* visitor) const {
  std::lock_guard<std::mutex> lock(regularisationMutex_);
  for (const CachedRegularisation& c : regularisations_)
    if (c.temporal == options.temporal && c.lower == options.lower && c.upper == options.upper) return c.result;
  GlobalRegularisationOptions cv = setup_.globalRegularisation;
  cv.threads = setup_.threads;
  auto result = std::make_shared<const GlobalRegularisationResult>(crossValidateGlobalRegularisation(
      *rig_, featureVertices_, costs_->sigma2(), numFrames(), [&](int f) { return featureDisplacements(f); }, options,
      cv, visitor));
  regularisations_.push_back({options.temporal, options.lower, options.upper, result});
  return result;
}

GlobalSolveOptions Retargeter::resolveGlobalOptions(const GlobalSolveOptions& options, SolveVisitor* visitor) const {
  GlobalSolveOptions out = options;
  if (options.regularisation == GlobalRegularisation::Off) {
    out.l1 = out.l2 = 0.0;
  } else if (options.regularisation == GlobalRegularisation::Auto) {
    const auto cv = globalRegularisation(options, visitor);
    out.l1 = cv->l1;
    out.l2 = cv->l2;
    out.regularisation = GlobalRegularisation::Manual;
  }
  return out;
}

bool Retargeter::solverStateBuilt(SolverKind kind) const {
  switch (kind) {
    case SolverKind::Global:
      return global_.built();
    case SolverKind::PoseSets:
      return poseSets_.built();
    case SolverKind::Independent:
    case SolverKind::Bp:
      return true;
  }
  return false;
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
  for (int m = 0; m < D.rows(); ++m) out.row(m) = rig_->neutral.row(markerVertices_[m]) + D.row(m);
  return out;
}

int Retargeter::threadCount() const {
  return resolveThreads(setup_.threads, 64);
}

std::shared_ptr<const FrameCosts> Retargeter::frameCosts(int frame) {
  // One frame of a large feature set is worth splitting over features (precompute splits over frames instead).
  return frameCosts(frame, numFeatures() >= kAutoThreadFeatures ? threadCount() : 1);
}

std::shared_ptr<const FrameCosts> Retargeter::frameCosts(int frame, int threads) {
  return cache_.get(frame, [&](int f, FrameCosts& out) {
    out.projection = costs_->project(featureDisplacements(f));
    out.unary.resize(static_cast<size_t>(numFeatures()) * labels().size());
    costs_->unary(out.projection, out.unary.data(), threads);
  });
}

bool Retargeter::isCached(int frame) const {
  return cache_.contains(frame);
}

long Retargeter::cacheEvictions() const {
  return cache_.evictions();
}

void Retargeter::precompute(SolveVisitor* visitor) {
  const int nf = numFrames();
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false}, full{false};
  // Frames on several threads, each frame's features on one; the visitor hears only from the calling thread.
  parallelFor(nf, threadCount(), [&](int f, int thread) {
    const size_t bytes = frameCosts(f, 1)->bytes();
    // Past the cap, computing more would only evict what we just computed.
    if (cache_.bytes() + bytes > setup_.unaryCacheBytes) full = true;
    const int d = ++done;
    if (thread == 0 && visitor && !visitor->frame(f, d, nf)) cancelled = true;
    return !cancelled && !full;
  });
  if (cancelled) throw Cancelled();
}

double Retargeter::unaryMsTotal() const {
  return cache_.computeMs();
}
int Retargeter::unaryFramesComputed() const {
  return cache_.framesComputed();
}
size_t Retargeter::cachedBytes() const {
  return cache_.bytes();
}

std::unique_ptr<BpSolver> Retargeter::makeBpSolver(const BpOptions& options) const {
  return std::make_unique<BpSolver>(labels(), graph_, options);
}

void Retargeter::fitPairWeights(const FrameCosts& costs, const FrameSolution* previous, FeatureWeights& w) const {
  const int nf = numFeatures();
  const FeatureWeights* held = previous ? &previous->pairs() : nullptr;
  w.wa.resize(nf);
  w.wb.resize(nf);
  for (int i = 0; i < nf; ++i) {
    if (costs.projection.present[i] == 0 && held && !held->labels.empty() && held->labels[i] == w.labels[i]) {
      // Nothing observed in the patch this frame: hold the last weights rather than snapping to neutral.
      w.wa[i] = held->wa[i];
      w.wb[i] = held->wb[i];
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
  if (previous && !previous->solved()) previous = nullptr;
  if (params.constraints && !params.constraints->empty() && params.solver != SolverKind::Bp &&
      params.solver != SolverKind::Independent)
    throw Error(params.constraints->source + ": constraints apply to the bp and independent solvers, not to " +
                solverName(params.solver));
  switch (params.solver) {
    case SolverKind::Global:
      if (params.global.regularisation == GlobalRegularisation::Auto) {
        SolveParams resolved = params;
        resolved.global = resolveGlobalOptions(params.global, visitor);
        return solveGlobalFrame(frame, previous, resolved);
      }
      return solveGlobalFrame(frame, previous, params);
    case SolverKind::PoseSets:
      return solvePoseSetFrame(frame, previous, params, visitor);
    case SolverKind::Independent:
    case SolverKind::Bp:
      break;
  }
  return solvePairFrame(frame, previous, params, bp, visitor);
}

const float* Retargeter::constrainedUnary(int frame, const FrameCosts& costs, const SolveParams& params,
                                          std::vector<float>& scratch) const {
  if (!params.constraints || !params.constraints->touches(frame)) return costs.unary.data();
  scratch = costs.unary;
  params.constraints->apply(frame, labels(), scratch.data());
  return scratch.data();
}

FrameSolution Retargeter::solvePairFrame(int frame, const FrameSolution* previous, const SolveParams& params,
                                         BpSolver* bp, SolveVisitor* visitor) {
  auto costs = frameCosts(frame);
  std::vector<float> scratch;
  const float* unary = constrainedUnary(frame, *costs, params, scratch);
  // Any solved kind's pairs: after a change of solver the previous frame may come from another kind.
  static const std::vector<int> none;
  const std::vector<int>& prevLabels = previous ? previous->pairs().labels : none;
  FeatureWeights pairs;
  BpFrameStats stats;
  if (params.solver == SolverKind::Independent) {
    solveIndependent(unary, numFeatures(), labels().size(), pairs.labels);
  } else {
    std::unique_ptr<BpSolver> local;
    if (!bp) {
      local = makeBpSolver(params.bp);
      bp = local.get();
    }
    bp->setOptions(params.bp);
    stats = bp->solveFrame(unary, prevLabels, params.ks, params.kt, pairs.labels, visitor, frame);
  }
  fitPairWeights(*costs, previous, pairs);
  if (params.refit.enabled) {
    // The pairs stay; only their weights are re-solved so that the blend fits the markers.
    PoseSetWeights sets = poseSetsFromPairs(labels(), pairs);
    const PoseSetWeights prevSets = previous && !previous->pairs().labels.empty()
                                        ? poseSetsFromPairs(labels(), previous->pairs())
                                        : PoseSetWeights{};
    blendRefit().refit(featureDisplacements(frame), sets, params.refit, prevSets.empty() ? nullptr : &prevSets);
    for (int i = 0; i < numFeatures(); ++i) {
      pairs.wa[i] = sets.weights[2 * i];
      pairs.wb[i] = sets.weights[2 * i + 1];
    }
  }
  const EnergyTerms energy = frameEnergy(labels(), graph_, unary, pairs.labels, prevLabels, params.ks, params.kt);
  if (params.solver == SolverKind::Independent) return IndependentFrame{std::move(pairs), energy};
  BpFrame out{std::move(pairs), energy, stats};
  if (params.certify) {
    const TreeBound& tb = treeBound_.get([&] { return std::make_unique<TreeBound>(labels(), graph_); });
    out.lowerBound = tb.bound(unary, prevLabels, params.ks, params.kt, energy.total(), params.bound).bound;
  }
  return out;
}

void Retargeter::solve(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor) {
  out.params = params;
  out.frames.assign(numFrames(), FrameSolution{});
  out.unaryMs = 0.0;
  out.solveMs = 0.0;
  out.globalRegularisation.reset();
  SolveParams run = params;  // what each frame is solved with (the global solve's regularisation resolved once)
  if (params.solver == SolverKind::Global && params.global.regularisation == GlobalRegularisation::Auto) {
    out.globalRegularisation = globalRegularisation(params.global, visitor);
    run.global = resolveGlobalOptions(params.global, visitor);
    out.params.global.l1 = run.global.l1;
    out.params.global.l2 = run.global.l2;
  }
  // The warm-start messages of this pass; only BP has any (335 MB on the dense graph, so not for other kinds).
  std::unique_ptr<BpSolver> bp = params.solver == SolverKind::Bp ? makeBpSolver(params.bp) : nullptr;
  for (int f = 0; f < numFrames(); ++f) {
    if (params.solver != SolverKind::Global) {  // the global solve needs no unary costs
      const double unaryBefore = unaryMsTotal();
      frameCosts(f);
      out.unaryMs += unaryMsTotal() - unaryBefore;
    }
    auto t0 = Clock::now();
    out.frames[f] = solveFrame(f, f > 0 ? &out.frames[f - 1] : nullptr, run, bp.get(), visitor);
    out.solveMs += msSince(t0);
    if (visitor && !visitor->frame(f, f + 1, numFrames())) throw Cancelled();
  }
  if (params.solver == SolverKind::Bp && params.schedule == Schedule::Take && numFrames() > 1) {
    auto t0 = Clock::now();
    refineTake(run, out, visitor);
    out.solveMs += msSince(t0);
  }
}

void Retargeter::refineTake(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor) {
  // Block coordinate descent on the whole-take energy: frame f's labels are re-solved by BP with both temporal
  // terms, theta_f(l) = R_f(l) + k_t S(l, t_{f-1}) + k_t S(l, t_{f+1}), the neighbouring frames held, and kept only
  // if they lower that frame's share of the take energy (its unary, spatial and two temporal terms), so the take
  // energy never rises and ends at or below the causal solve's.
  const int nf = numFrames(), F = numFeatures(), L = labels().size();
  std::vector<float> unary(static_cast<size_t>(F) * L);
  std::unique_ptr<BpSolver> bp = makeBpSolver(params.bp);
  static const std::vector<int> none;
  auto localEnergy = [&](const float* u, const std::vector<int>& t, const std::vector<int>& before) {
    // frameEnergy's temporal term is against `before`; the term to the next frame is folded into u.
    return frameEnergy(labels(), graph_, u, t, before, params.ks, params.kt).total();
  };
  std::vector<int> candidate;
  for (int pass = 0; pass < params.takePasses; ++pass) {
    const bool backward = pass % 2 == 0;
    int changed = 0;
    for (int k = 0; k < nf; ++k) {
      const int f = backward ? nf - 1 - k : k;
      auto costs = frameCosts(f);
      const std::vector<int>& before = f > 0 ? out.frames[f - 1].pairs().labels : none;
      const std::vector<int>* after = f + 1 < nf ? &out.frames[f + 1].pairs().labels : nullptr;
      std::vector<float> scratch;
      const float* constrained = constrainedUnary(f, *costs, params, scratch);
      std::copy(constrained, constrained + unary.size(), unary.begin());
      if (after && params.kt != 0.0)
        for (int i = 0; i < F; ++i)
          for (int l = 0; l < L; ++l)
            unary[static_cast<size_t>(i) * L + l] +=
                static_cast<float>(params.kt) * static_cast<float>(labels().distance(l, (*after)[i]));
      const std::vector<int>& current = out.frames[f].pairs().labels;
      BpFrameStats stats = bp->solveFrame(unary.data(), before, params.ks, params.kt, candidate, visitor, f);
      if (candidate == current ||
          localEnergy(unary.data(), candidate, before) >= localEnergy(unary.data(), current, before) - 1e-9)
        continue;
      ++changed;
      FeatureWeights pairs;
      pairs.labels = candidate;
      fitPairWeights(*costs, f > 0 ? &out.frames[f - 1] : nullptr, pairs);
      const EnergyTerms energy = frameEnergy(labels(), graph_, constrained, pairs.labels, before, params.ks, params.kt);
      out.frames[f] = BpFrame{std::move(pairs), energy, stats};
      // The next frame's causal energy terms are against this frame's labels: keep them consistent.
      if (after) {
        auto next = frameCosts(f + 1);
        std::vector<float> nextScratch;
        const float* nextUnary = constrainedUnary(f + 1, *next, params, nextScratch);
        BpFrame& n = std::get<BpFrame>(out.frames[f + 1]);
        n.energy = frameEnergy(labels(), graph_, nextUnary, n.pairs.labels, candidate, params.ks, params.kt);
      }
    }
    if (visitor && !visitor->frame(nf - 1, nf, nf)) throw Cancelled();
    if (changed == 0) break;
  }
}

double Retargeter::takeEnergy(const TakeSolution& solution) {
  double total = 0.0;
  static const std::vector<int> none;
  for (int f = 0; f < static_cast<int>(solution.frames.size()); ++f) {
    const FrameSolution& s = solution.frames[f];
    if (!std::holds_alternative<BpFrame>(s) && !std::holds_alternative<IndependentFrame>(s))
      return std::numeric_limits<double>::quiet_NaN();
    auto costs = frameCosts(f);
    total += frameEnergy(labels(), graph_, costs->unary.data(), s.pairs().labels,
                         f > 0 ? solution.frames[f - 1].pairs().labels : none, solution.params.ks, solution.params.kt)
                 .total();
  }
  return total;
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
  auto pairs = [&](const FeatureWeights& w) {
    if (setup_.poseBlend.isDefault())
      blender_->blend(labels(), w, out);
    else
      poseSetBlender().blend(poseSetsFromPairs(labels(), w), out);
  };
  std::visit(Overloaded{[](const UnsolvedFrame&) { throw Error("internal: blending a frame that is not solved"); },
                        [&](const IndependentFrame& s) { pairs(s.pairs); }, [&](const BpFrame& s) { pairs(s.pairs); },
                        [&](const GlobalFrame& s) { out = rig_->evaluate(s.weights); },
                        [&](const PoseSetFrame& s) { poseSetBlender().blend(s.sets, out); }},
             static_cast<const FrameSolution::variant&>(frame));
}

Eigen::VectorXd Retargeter::poseCurves(const FrameSolution& frame) const {
  auto pairs = [&](const FeatureWeights& w) -> Eigen::VectorXd {
    if (setup_.poseBlend.isDefault()) return blender_->meanPoseWeights(labels(), w);
    return poseSetBlender().meanPoseWeights(poseSetsFromPairs(labels(), w), movingVertices_);
  };
  return std::visit(
      Overloaded{[](const UnsolvedFrame&) -> Eigen::VectorXd {
                   throw Error("internal: pose curves of a frame that is not solved");
                 },
                 [&](const IndependentFrame& s) { return pairs(s.pairs); },
                 [&](const BpFrame& s) { return pairs(s.pairs); },
                 [&](const GlobalFrame& s) -> Eigen::VectorXd { return s.weights; },
                 [&](const PoseSetFrame& s) { return poseSetBlender().meanPoseWeights(s.sets, movingVertices_); }},
      static_cast<const FrameSolution::variant&>(frame));
}

FrameSolution Retargeter::solvePoseSetFrame(int frame, const FrameSolution* previous, const SolveParams& params,
                                            SolveVisitor* visitor) {
  auto costs = frameCosts(frame);  // the projection is shared with the pair solvers' cache
  // The previous frame's sets, when it was solved with sets of this size.
  const PoseSetFrame* before = previous ? std::get_if<PoseSetFrame>(previous) : nullptr;
  std::vector<uint64_t> prev;
  if (before && before->sets.k == params.sets.setSize) {
    prev.resize(numFeatures());
    for (int i = 0; i < numFeatures(); ++i) prev[i] = before->sets.mask(i);
  }
  const PoseSetSolver& solver = poseSetSolver();
  const SetFrameCosts setCosts = solver.frameCosts(costs->projection, prev, params.sets);
  PoseSetFrame out;
  double energy = 0.0;
  out.sets = solver.solve(setCosts, prev, params.ks, params.kt, params.bp, &out.bp, &energy, visitor, frame);
  const int nf = numFeatures(), k = out.sets.k;
  for (int i = 0; i < nf; ++i) {
    if (costs->projection.present[i] != 0 || prev.empty() || before->sets.mask(i) != out.sets.mask(i)) continue;
    // Nothing observed in the patch this frame: hold the last weights rather than snapping to neutral.
    for (int q = 0; q < k; ++q)
      out.sets.weights[static_cast<size_t>(i) * k + q] = before->sets.weights[static_cast<size_t>(i) * k + q];
  }
  if (params.refit.enabled)
    blendRefit().refit(featureDisplacements(frame), out.sets, params.refit,
                       before && !before->sets.empty() ? &before->sets : nullptr);
  out.pairs = dominantPairs(labels(), out.sets);
  out.energy.unary = energy;  // the whole set energy (unary + temporal + spatial) is reported as one number
  return out;
}

FrameSolution Retargeter::solveGlobalFrame(int frame, const FrameSolution* previous, const SolveParams& params) const {
  GlobalFrame out;
  const GlobalFrame* before = previous ? std::get_if<GlobalFrame>(previous) : nullptr;
  const Eigen::VectorXd* prev = before ? &before->weights : nullptr;
  Eigen::VectorXd w;
  if (prev) w = *prev;
  double data = 0.0, temporal = 0.0, prior = 0.0;
  out.qp = globalSolver().solveFrame(featureDisplacements(frame), prev, params.global, w, &data, &temporal, &prior);
  out.energy.unary = data + prior;  // the per-frame terms: data and the L1 / L2 prior
  out.energy.temporal = temporal;
  // Each feature's two most contributing poses, for displays that show pose pairs.
  const Rig& rig = *rig_;
  const int nf = numFeatures(), np = rig.numPoses();
  out.pairs.labels.resize(nf);
  out.pairs.wa.resize(nf);
  out.pairs.wb.resize(nf);
  for (int i = 0; i < nf; ++i) {
    const int v = featureVertices_[i];
    int best = 0, second = 1;
    double cBest = -1.0, cSecond = -1.0;
    for (int p = 0; p < np; ++p) {
      const double c = w[p] * rig.deltas[p].row(v).norm();
      if (c > cBest) {
        second = best, cSecond = cBest;
        best = p, cBest = c;
      } else if (c > cSecond) {
        second = p, cSecond = c;
      }
    }
    if (best == second) second = best == 0 ? 1 : 0;
    const int a = std::min(best, second), b = std::max(best, second);
    out.pairs.labels[i] = labels().index(a, b);
    out.pairs.wa[i] = static_cast<float>(w[a]);
    out.pairs.wb[i] = static_cast<float>(w[b]);
  }
  out.weights = std::move(w);
  return out;
}

}  // namespace blendmap::core
