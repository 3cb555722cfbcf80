#include "app/studio/solve_scheduler.h"

#include <algorithm>
#include <limits>

#include "core/retarget/solve_limits.h"
#include "core/solve/visitor.h"
#include "core/util/error.h"

namespace blendmap::studio {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

/// Publishes every finished frame of the worker's pass and stops when the parameters changed again.
class SolveScheduler::PublishVisitor : public core::CancelFlagVisitor {
 public:
  PublishVisitor(SolveScheduler& s, bool baseline, uint64_t generation, const core::TakeSolution* out)
      : core::CancelFlagVisitor(s.cancel_), s_(s), baseline_(baseline), generation_(generation), out_(out) {}
  bool frame(int f, int done, int total) override {
    if (out_) {
      const core::FrameSolution& sol = out_->frames[f];
      FrameStats stats = s_.computeStats(f, sol, f > 0 ? &out_->frames[f - 1] : nullptr);
      std::lock_guard<std::mutex> lock(s_.mutex_);
      if (s_.generation_ != generation_) return false;
      s_.publishLocked(baseline_, f, sol, std::move(stats), ui::FrameStatus::Solved);
      auto& frames = baseline_ ? s_.baseline_ : s_.primary_;
      if (f + 1 < static_cast<int>(frames.size())) frames[f + 1].status = ui::FrameStatus::InProgress;
    }
    {
      std::lock_guard<std::mutex> lock(s_.mutex_);
      s_.progress_.done = done;
      s_.progress_.total = total;
    }
    return core::CancelFlagVisitor::frame(f, done, total);
  }

 private:
  SolveScheduler& s_;
  bool baseline_;
  uint64_t generation_;
  const core::TakeSolution* out_;
};

SolveScheduler::SolveScheduler(Document& doc, const SchedulerOptions& options)
    : doc_(doc), options_(options), heldOut_(doc.take.numMarkers(), true) {
  for (int m : doc.retargeter->featureMarkers()) heldOut_[m] = false;
  primary_.resize(doc.numFrames());
  baseline_.resize(doc.numFrames());
  if (options_.background) worker_ = std::thread([this] { workerLoop(); });
}

SolveScheduler::~SolveScheduler() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

FrameStats SolveScheduler::computeStats(int f, const core::FrameSolution& s,
                                        const core::FrameSolution* previous) const {
  const core::Retargeter& r = *doc_.retargeter;
  FrameStats st;
  // Blend through the Retargeter so every solver kind (pose pairs, global weights, ...) is measured the same way.
  Eigen::MatrixXd mesh;
  r.blendFrame(s, mesh);
  core::measureMarkers(mesh, r.targetPositions(f), r.markerVertices(), heldOut_, st);
  if (options_.denseStats && !doc_.truth.empty())
    core::measureDense(mesh, doc_.truth[f], doc_.rig.neutral, doc_.faceVertices, st);
  if (previous && !previous->solved()) previous = nullptr;
  // Pose sets are measured as sets (as report.json does); the other kinds by their pairs.
  const core::PoseSetFrame* sets = std::get_if<core::PoseSetFrame>(&s);
  const core::PoseSetFrame* prevSets = previous ? std::get_if<core::PoseSetFrame>(previous) : nullptr;
  if (sets) {
    auto masks = [](const core::PoseSetWeights& w) {
      std::vector<uint64_t> m(w.numFeatures());
      for (int i = 0; i < w.numFeatures(); ++i) m[i] = w.mask(i);
      return m;
    };
    const std::vector<uint64_t> now = masks(sets->sets);
    const std::vector<uint64_t> before = prevSets ? masks(prevSets->sets) : std::vector<uint64_t>{};
    core::measureSetLabels(now, prevSets ? &before : nullptr, st);
  } else {
    core::measureLabels(s.pairs().labels, previous ? &previous->pairs().labels : nullptr, r.labels(), st);
  }
  const int nf = r.numFeatures();
  st.featureError.resize(nf);
  for (int i = 0; i < nf; ++i) st.featureError[i] = st.markerError[r.featureMarkers()[i]];
  st.energy = s.energy().total();
  st.meanWeights = r.poseCurves(s).cast<float>();
  return st;
}

void SolveScheduler::publishLocked(bool baseline, int f, const core::FrameSolution& s, FrameStats stats,
                                   ui::FrameStatus status) {
  SolvedFrame& slot = (baseline ? baseline_ : primary_)[f];
  slot.solution = s;
  slot.stats = std::move(stats);
  slot.status = status;
  slot.revision = nextRevision_++;
  revision_.store(nextRevision_);
}

double SolveScheduler::setParams(const core::SolveParams& params, int visibleFrame) {
  namespace lim = core::limits;
  if (!lim::kKs.contains(params.ks)) throw core::Error("k_s must be in " + lim::kKs.text());
  if (!lim::kKt.contains(params.kt)) throw core::Error("k_t must be in " + lim::kKt.text());
  if (!lim::kMaxSweeps.contains(params.bp.maxSweeps))
    throw core::Error("the iteration cap must be in " + lim::kMaxSweeps.text());
  if (!lim::kDamping.contains(params.bp.damping)) throw core::Error("damping must be in " + lim::kDamping.text());
  const int nf = doc_.numFrames();
  visibleFrame = std::clamp(visibleFrame, 0, nf - 1);
  uint64_t generation;
  core::FrameSolution previous;
  bool havePrevious = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation = ++generation_;
    cancel_ = true;  // the worker stops at its next sweep
    for (auto& fr : primary_) fr.status = ui::FrameStatus::Stale;
    if (visibleFrame > 0 && primary_[visibleFrame - 1].solution.solved()) {
      previous = primary_[visibleFrame - 1].solution;
      havePrevious = true;
    }
    revision_.store(++nextRevision_);
  }
  params_ = params;
  haveParams_ = true;

  // The visible frame, now, on this thread.
  const auto t0 = Clock::now();
  if (!visibleBp_) visibleBp_ = doc_.retargeter->makeBpSolver(params.bp);
  core::FrameSolution sol =
      doc_.retargeter->solveFrame(visibleFrame, havePrevious ? &previous : nullptr, params, visibleBp_.get());
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  FrameStats stats = computeStats(visibleFrame, sol, havePrevious ? &previous : nullptr);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publishLocked(false, visibleFrame, sol, std::move(stats), ui::FrameStatus::Preview);
    job_ = Job{params, generation};
    pending_ = true;
  }
  if (options_.background) {
    wake_.notify_all();
  } else {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = false;
      running_ = true;
      cancel_ = false;
    }
    runJob(Job{params, generation});
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  }
  return ms;
}

void SolveScheduler::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return quit_ || pending_; });
    if (quit_) return;
    Job job = job_;
    pending_ = false;
    running_ = true;
    cancel_ = false;
    lock.unlock();
    runJob(job);
    lock.lock();
    running_ = false;
    if (!pending_) idleCv_.notify_all();
  }
}

void SolveScheduler::runJob(const Job& job) {
  core::Retargeter& r = *doc_.retargeter;
  const int nf = doc_.numFrames();
  auto startPhase = [&](const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.running = true;
    progress_.phase = name;
    progress_.done = 0;
    progress_.total = nf;
    phaseStart_ = Clock::now();
  };
  try {
    if (!unariesDone_) {
      startPhase("unary costs");
      PublishVisitor v(*this, false, job.generation, nullptr);
      r.precompute(&v);
      unariesDone_ = true;
    }
    if (options_.baseline && !baselineDone_) {
      startPhase("baseline");
      core::SolveParams p = job.params;
      p.solver = core::SolverKind::Independent;
      core::TakeSolution out;
      // The baseline does not depend on the parameters, so it is never stale: publish it whatever the generation.
      class BaselineVisitor : public core::SolveVisitor {
       public:
        BaselineVisitor(SolveScheduler& s, const core::TakeSolution& out) : s_(s), out_(out) {}
        bool frame(int f, int done, int total) override {
          FrameStats st = s_.computeStats(f, out_.frames[f], f > 0 ? &out_.frames[f - 1] : nullptr);
          std::lock_guard<std::mutex> lock(s_.mutex_);
          s_.publishLocked(true, f, out_.frames[f], std::move(st), ui::FrameStatus::Solved);
          s_.progress_.done = done;
          s_.progress_.total = total;
          return !s_.quit_;
        }

       private:
        SolveScheduler& s_;
        const core::TakeSolution& out_;
      } v(*this, out);
      r.solve(p, out, &v);
      baselineDone_ = true;
    }
    startPhase(core::solverName(job.params.solver) == "bp" ? "BP" : "independent");
    const auto t0 = Clock::now();
    core::TakeSolution out;
    PublishVisitor v(*this, false, job.generation, &out);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (generation_ == job.generation && nf > 0 && primary_[0].status != ui::FrameStatus::Preview)
        primary_[0].status = ui::FrameStatus::InProgress;
    }
    r.solve(job.params, out, &v);
    const double seconds = secondsSince(t0);
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.lastTakeSeconds = seconds;
    progress_.running = false;
    progress_.phase.clear();
    lastMsPerFrame_ = 1000.0 * seconds / std::max(1, nf);
  } catch (const core::Cancelled&) {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.running = false;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.running = false;
    progress_.error = std::string("background solve failed: ") + e.what();
  }
}

bool SolveScheduler::frame(bool baseline, int f, SolvedFrame& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  if (f < 0 || f >= static_cast<int>(frames.size()) || !frames[f].solution.solved()) return false;
  out = frames[f];
  return true;
}

uint64_t SolveScheduler::frameRevision(bool baseline, int f) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  if (f < 0 || f >= static_cast<int>(frames.size())) return 0;
  return frames[f].revision;
}

void SolveScheduler::snapshot(bool baseline, std::vector<ui::FrameStatus>& status,
                              std::vector<FrameStats>& stats) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  status.resize(frames.size());
  stats.resize(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    status[f] = frames[f].solution.solved() ? frames[f].status : ui::FrameStatus::Stale;
    if (frames[f].status == ui::FrameStatus::InProgress) status[f] = ui::FrameStatus::InProgress;
    stats[f] = frames[f].solution.solved() ? frames[f].stats : FrameStats{};
    if (!frames[f].solution.solved()) stats[f].energy = std::numeric_limits<double>::quiet_NaN();
  }
}

void SolveScheduler::frames(bool baseline, std::vector<SolvedFrame>& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out = baseline ? baseline_ : primary_;
}

std::vector<std::vector<int>> SolveScheduler::solvedLabels(bool baseline) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  std::vector<std::vector<int>> out;
  for (const auto& fr : frames) {
    if (!fr.solution.solved()) break;
    out.push_back(fr.solution.pairs().labels);
  }
  return out;
}

bool SolveScheduler::completeSolution(bool baseline, core::TakeSolution& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  out.frames.clear();
  for (const auto& fr : frames) {
    if (!fr.solution.solved() || fr.status != ui::FrameStatus::Solved) return false;
    out.frames.push_back(fr.solution);
  }
  out.params = params_;
  if (baseline) out.params.solver = core::SolverKind::Independent;
  return !out.frames.empty();
}

bool SolveScheduler::solvedThrough(bool baseline, int f) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& frames = baseline ? baseline_ : primary_;
  f = std::min(f, static_cast<int>(frames.size()) - 1);
  for (int k = 0; k <= f; ++k)
    if (!frames[k].solution.solved() || frames[k].status != ui::FrameStatus::Solved) return false;
  return true;
}

SchedulerProgress SolveScheduler::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SchedulerProgress p = progress_;
  p.running = progress_.running || pending_ || running_;
  if (progress_.running) {
    p.elapsedSeconds = secondsSince(phaseStart_);
    if (p.done > 0) p.etaSeconds = p.elapsedSeconds / p.done * (p.total - p.done);
    if (p.phase != "BP" && p.phase != "independent" && lastMsPerFrame_ > 0 && p.etaSeconds >= 0)
      p.etaSeconds += lastMsPerFrame_ * p.total / 1000.0;
  }
  return p;
}

bool SolveScheduler::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !pending_ && !running_;
}

void SolveScheduler::wait() const {
  std::unique_lock<std::mutex> lock(mutex_);
  idleCv_.wait(lock, [&] { return !pending_ && !running_; });
}

}  // namespace blendmap::studio
