#pragma once
// Lazy<T>: a value built on first use, once, by whichever thread asks first (std::call_once); the others wait for
// it. For state only some uses of an object need (the Retargeter's per-solver state): an object that is never asked
// never pays for it. If building throws, nothing is stored and the next get() tries again.

#include <atomic>
#include <memory>
#include <mutex>
#include <type_traits>

namespace blendmap::core {

template <class T>
class Lazy {
 public:
  /// The value, built by `make()` (returning T or std::unique_ptr<T>) if this is the first call.
  template <class Make>
  T& get(Make&& make) const {
    std::call_once(once_, [&] {
      if constexpr (std::is_convertible_v<decltype(make()), std::unique_ptr<T>>)
        value_ = make();
      else
        value_ = std::make_unique<T>(make());
      built_.store(true, std::memory_order_release);
    });
    return *value_;
  }
  /// Whether the value has been built.
  bool built() const { return built_.load(std::memory_order_acquire); }

 private:
  mutable std::once_flag once_;
  mutable std::unique_ptr<T> value_;
  mutable std::atomic<bool> built_{false};
};

}  // namespace blendmap::core
