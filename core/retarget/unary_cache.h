#pragma once
// The Retargeter's cache of per-frame costs: each frame's projection and unary costs (F by L floats: 0.66 MB a frame
// on ICT-FaceKit with 100 markers, 68 MB dense) computed once and kept, so a change of k_s, k_t or the solver
// re-runs only the solve.
//
// Memory is capped in bytes: past the cap the least recently used frames are evicted (and recomputed when asked for
// again). A frame larger than the whole cap is not cached, but the last such frame is kept aside, so the solve that
// asked for it does not compute it twice. Buffers of evicted frames that nobody holds any more are reused by the
// next frames computed: a fresh 60 MB allocation per dense frame costs more in page faults and zeroing than the
// costs themselves (measured: 200 against 26 ms per frame on ICT-FaceKit's 9,409 features).
//
// Thread-safe: frames are computed outside the lock, so threads compute different frames at once; if two compute
// the same frame, the first to finish is kept and both callers get it.

#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

#include "core/model/patch_costs.h"

namespace blendmap::core {

/// A cached frame: the projection of its targets and the unary costs (F by L, row-major).
struct FrameCosts {
  FrameProjection projection;
  std::vector<float> unary;
  size_t bytes() const;
};

class UnaryCache {
 public:
  /// Fills a frame's costs. `out.unary` may hold a recycled buffer of any size on entry (resize it, do not assume
  /// its contents).
  using Compute = std::function<void(int frame, FrameCosts& out)>;

  /// `numFrames` frames, at most `capBytes` bytes of FrameCosts::bytes() cached.
  UnaryCache(int numFrames, size_t capBytes);

  /// The frame's costs: the cached ones (the frame becomes the most recently used), else computed by `compute` and
  /// cached. What is returned stays valid for its holder even after the frame is evicted.
  std::shared_ptr<const FrameCosts> get(int frame, const Compute& compute);
  /// Whether a frame's costs are in the cache now.
  bool contains(int frame) const;
  int numFrames() const { return static_cast<int>(entries_.size()); }
  size_t capBytes() const { return capBytes_; }
  /// Bytes cached now (never above capBytes()).
  size_t bytes() const;
  /// Frames evicted so far.
  long evictions() const;
  /// Frames computed so far (recomputations included) and the milliseconds that took.
  int framesComputed() const;
  double computeMs() const;

 private:
  /// Drops a reference held by the cache, keeping its buffer for reuse when nobody else holds it. Under mutex_.
  void release(std::shared_ptr<FrameCosts>& costs);

  const size_t capBytes_;
  mutable std::mutex mutex_;
  // Held as non-const so an evicted buffer can be reused; handed out as const.
  std::vector<std::shared_ptr<FrameCosts>> entries_;
  std::list<int> lru_;                           ///< cached frames, most recently used first
  std::vector<std::list<int>::iterator> lruAt_;  ///< per frame: its place in lru_ (valid while cached)
  std::shared_ptr<FrameCosts> oversized_;        ///< the last frame too large for the cap
  int oversizedFrame_ = -1;
  std::vector<std::vector<float>> spare_;  ///< unary buffers of evicted frames, for the next frames computed
  long evictions_ = 0;
  size_t bytes_ = 0;
  double computeMs_ = 0.0;
  int computed_ = 0;
};

}  // namespace blendmap::core
