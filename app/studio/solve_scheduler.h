#pragma once
// Incremental re-solves for the studio (issue #3, "Parameters").
//
// A parameter change (k_s, k_t, iteration cap, damping, solver) goes through setParams(), which
//  1. marks every frame stale and tells the background worker to stop (it does so at its next BP sweep, through
//     the CancelFlagVisitor it solves with),
//  2. re-solves the visible frame at once on the calling (UI) thread: cached unaries, the scheduler's own warm BP
//     messages, and the previous frame's labels from the current solution; this is the "viewport follows the
//     slider" step and its time is returned,
//  3. queues a causal re-solve of the whole take on the worker, which publishes each finished frame (copied under
//     the scheduler's mutex inside the visitor's frame() callback, as Retargeter::solve fills out.frames[f] before
//     calling it).
// The independent baseline (the compare view's other half) does not depend on k_s, k_t or BP settings, so it is
// solved once per document, after the unaries are computed. Per-frame statistics (core/metrics/frame_metrics.h:
// flips, marker and dense RMS; energy, mean pose weights) are computed by whichever thread solved the frame. All
// accessors copy under the lock.

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/studio/document.h"
#include "core/metrics/frame_metrics.h"
#include "core/retarget/retargeter.h"
#include "ui/studio_model.h"

namespace blendmap::studio {

struct SchedulerOptions {
  /// Run the whole-take pass on a worker thread (off: setParams runs it before returning; tests use this).
  bool background = true;
  /// Also solve the independent baseline once per document (the compare view).
  bool baseline = true;
  /// Blend every finished frame fully for dense RMS when the document has a truth cache (costs one blend a frame).
  bool denseStats = true;
};

/// Statistics of one solved frame: core/metrics' per-frame metrics of its blended mesh and labels (the numbers
/// report.json sums), plus what the studio shows beside them. Marker sums cover the features only (held-out markers
/// apart); the dense sums need the document's truth and SchedulerOptions::denseStats.
struct FrameStats : core::FrameMetrics {
  double energy = 0.0;           ///< F(T) of the frame, normalised cost units
  Eigen::VectorXf meanWeights;   ///< P: each pose's weight averaged over the moving vertices
  Eigen::VectorXf featureError;  ///< F: each feature's marker error, rig units (NaN: missing)
};

struct SolvedFrame {
  core::FrameSolution solution;
  FrameStats stats;
  ui::FrameStatus status = ui::FrameStatus::Stale;
  uint64_t revision = 0;  ///< changes whenever this frame's solution is replaced
};

struct SchedulerProgress {
  bool running = false;
  std::string phase;        ///< "unary costs", "baseline", "BP" or "independent"
  int done = 0, total = 0;  ///< frames of the phase
  double elapsedSeconds = 0.0;
  double etaSeconds = -1.0;       ///< estimate of the time left over all remaining phases (-1: unknown)
  double lastTakeSeconds = -1.0;  ///< duration of the last complete whole-take pass (solve only)
  std::string error;              ///< an unexpected failure of the worker, for the status line
};

class SolveScheduler {
 public:
  SolveScheduler(Document& doc, const SchedulerOptions& options = {});
  ~SolveScheduler();
  SolveScheduler(const SolveScheduler&) = delete;
  SolveScheduler& operator=(const SolveScheduler&) = delete;

  /// Applies new parameters (see the header comment). Returns the visible frame's re-solve time, milliseconds.
  /// Throws core::Error for invalid parameters (the previous ones stay in force).
  double setParams(const core::SolveParams& params, int visibleFrame);
  /// Parameters in force (UI thread).
  const core::SolveParams& params() const { return params_; }

  /// Copies frame f of the primary solution (`baseline` false) or of the baseline. False if never solved.
  bool frame(bool baseline, int f, SolvedFrame& out) const;
  /// Revision of frame f (0: never solved); cheap check before frame().
  uint64_t frameRevision(bool baseline, int f) const;
  /// Status and statistics of every frame.
  void snapshot(bool baseline, std::vector<ui::FrameStatus>& status, std::vector<FrameStats>& stats) const;
  /// Copies every frame (solutions, statistics, status) of the primary solution or of the baseline.
  void frames(bool baseline, std::vector<SolvedFrame>& out) const;
  /// Labels of frames 0.. while they are solved (any parameters), for take metrics.
  std::vector<std::vector<int>> solvedLabels(bool baseline) const;
  /// Every frame's solution, when all are solved with the current parameters (for export); false otherwise.
  bool completeSolution(bool baseline, core::TakeSolution& out) const;
  /// Frames 0..f all solved with the current parameters.
  bool solvedThrough(bool baseline, int f) const;
  /// Bumps on every publish; the UI re-reads only when it changed.
  uint64_t revision() const { return revision_.load(); }
  SchedulerProgress progress() const;
  /// True when no pass is queued or running.
  bool idle() const;
  /// Blocks until idle.
  void wait() const;

 private:
  struct Job {
    core::SolveParams params;
    uint64_t generation = 0;
  };
  class PublishVisitor;
  void workerLoop();
  void runJob(const Job& job);
  FrameStats computeStats(int f, const core::FrameSolution& s, const core::FrameSolution* previous) const;
  void publishLocked(bool baseline, int f, const core::FrameSolution& s, FrameStats stats, ui::FrameStatus status);

  Document& doc_;
  SchedulerOptions options_;
  std::vector<bool> heldOut_;  ///< per take marker: not a feature (measured apart from the features)
  core::SolveParams params_;
  bool haveParams_ = false;
  std::unique_ptr<core::BpSolver> visibleBp_;  ///< UI thread's warm messages

  mutable std::mutex mutex_;
  mutable std::condition_variable wake_, idleCv_;
  std::vector<SolvedFrame> primary_, baseline_;
  std::atomic<uint64_t> revision_{0};
  uint64_t nextRevision_ = 1;
  uint64_t generation_ = 0;  ///< latest parameters
  bool pending_ = false, running_ = false, quit_ = false;
  Job job_;
  std::atomic<bool> cancel_{false};
  bool unariesDone_ = false, baselineDone_ = false;
  SchedulerProgress progress_;
  std::chrono::steady_clock::time_point phaseStart_;
  double lastMsPerFrame_ = -1.0;
  std::thread worker_;
};

}  // namespace blendmap::studio
