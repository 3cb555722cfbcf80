#pragma once
// Progress reports and cancellation for solvers (in the spirit of OpenGM's `infer(visitor)`).
//
// Solvers call the visitor; a `false` return asks them to stop, which they do by throwing Cancelled at the next
// safe point (between BP sweeps or between frames). The studio's progress bars, time estimates and incremental
// re-solves are built on this and never reach into solver internals.

#include <atomic>

namespace blendmap::core {

class SolveVisitor {
 public:
  virtual ~SolveVisitor() = default;
  /// After each BP sweep (forward + backward) of one frame. `change` is the largest message change of the sweep.
  virtual bool sweep(int frameIndex, int sweep, double change) {
    (void)frameIndex, (void)sweep, (void)change;
    return true;
  }
  /// After each frame of a take is solved; `done` of `total` frames.
  virtual bool frame(int frameIndex, int done, int total) {
    (void)frameIndex, (void)done, (void)total;
    return true;
  }
};

/// A visitor that stops when a flag is raised (set from another thread).
class CancelFlagVisitor : public SolveVisitor {
 public:
  explicit CancelFlagVisitor(const std::atomic<bool>& flag) : flag_(flag) {}
  bool sweep(int, int, double) override { return !flag_.load(std::memory_order_relaxed); }
  bool frame(int, int, int) override { return !flag_.load(std::memory_order_relaxed); }

 private:
  const std::atomic<bool>& flag_;
};

}  // namespace blendmap::core
