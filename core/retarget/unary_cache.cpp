#include "core/retarget/unary_cache.h"

#include <atomic>
#include <chrono>

namespace blendmap::core {

size_t FrameCosts::bytes() const {
  size_t b = unary.size() * sizeof(float) + static_cast<size_t>(projection.b.size()) * sizeof(float);
  for (const auto& g : projection.partialGrams) b += static_cast<size_t>(g.size()) * sizeof(float);
  return b + projection.c.size() * sizeof(float) + projection.present.size() * 2 * sizeof(int);
}

UnaryCache::UnaryCache(int numFrames, size_t capBytes)
    : capBytes_(capBytes), entries_(static_cast<size_t>(numFrames)), lruAt_(static_cast<size_t>(numFrames)) {}

std::shared_ptr<const FrameCosts> UnaryCache::get(int frame, const Compute& compute) {
  std::shared_ptr<FrameCosts> costs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (entries_[frame]) {
      lru_.splice(lru_.begin(), lru_, lruAt_[frame]);
      return entries_[frame];
    }
    if (oversizedFrame_ == frame) return oversized_;
    costs = std::make_shared<FrameCosts>();
    if (!spare_.empty()) {
      costs->unary = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  compute(frame, *costs);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::lock_guard<std::mutex> lock(mutex_);
  computeMs_ += ms;
  ++computed_;
  if (entries_[frame]) {  // another thread won the race; keep one copy
    lru_.splice(lru_.begin(), lru_, lruAt_[frame]);
    return entries_[frame];
  }
  const size_t bytes = costs->bytes();
  if (bytes > capBytes_) {
    release(oversized_);
    oversized_ = costs;
    oversizedFrame_ = frame;
    return costs;
  }
  while (bytes_ + bytes > capBytes_ && !lru_.empty()) {
    const int old = lru_.back();
    lru_.pop_back();
    bytes_ -= entries_[old]->bytes();
    release(entries_[old]);
    ++evictions_;
  }
  entries_[frame] = costs;
  lru_.push_front(frame);
  lruAt_[frame] = lru_.begin();
  bytes_ += bytes;
  return costs;
}

void UnaryCache::release(std::shared_ptr<FrameCosts>& costs) {
  // A count of one cannot grow behind our back: every copy is handed out under mutex_, which the caller holds. The
  // fence orders our reuse after the last other holder's reads (its release of the count).
  if (costs && costs.use_count() == 1 && spare_.size() < 2) {
    std::atomic_thread_fence(std::memory_order_acquire);
    spare_.push_back(std::move(costs->unary));
  }
  costs.reset();
}

bool UnaryCache::contains(int frame) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<bool>(entries_[frame]);
}

size_t UnaryCache::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

long UnaryCache::evictions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evictions_;
}

int UnaryCache::framesComputed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computed_;
}

double UnaryCache::computeMs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computeMs_;
}

}  // namespace blendmap::core
