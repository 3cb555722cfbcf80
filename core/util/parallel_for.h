#pragma once
// One way to spread independent work over threads: parallelFor(n, threads, body) runs body over the indices
// 0 .. n-1 on `threads` threads, the calling thread among them, and returns once every thread is done.
//
// Indices are handed out one at a time in increasing order (a thread takes the next one when it finishes one), so
// uneven items balance themselves and the threads never need to agree on a partition. Nothing about the result may
// depend on which thread ran an index; where an order matters (BP's sweeps), solve/bp_solver.cpp keeps its own
// dataflow pool. The threads are started per call: meant for work of milliseconds or more (a rig's OBJ files, a
// take's frames, one large frame's features), not for inner loops.
//
// `body` takes (int index) or (int index, int thread), thread 0 being the calling thread (for work only the caller
// may do, such as reporting progress to a visitor that is not thread-safe), and returns void or bool: false stops
// the loop (indices already taken finish, no new one starts). An exception thrown by `body` stops the loop the same
// way and the first one is rethrown on the calling thread after all threads have joined.

#include <functional>
#include <type_traits>

namespace blendmap::core {

/// The thread count for an option where 0 means "every core": `requested` if positive, else the hardware
/// concurrency; clamped to [1, maxThreads].
int resolveThreads(int requested, int maxThreads = 256);

namespace detail {
void parallelForIndices(int n, int threads, const std::function<bool(int, int)>& body);
}

template <class Body>
void parallelFor(int n, int threads, Body&& body) {
  if constexpr (std::is_invocable_v<Body&, int, int>) {
    if constexpr (std::is_same_v<std::invoke_result_t<Body&, int, int>, bool>)
      detail::parallelForIndices(n, threads, [&](int i, int t) { return body(i, t); });
    else
      detail::parallelForIndices(n, threads, [&](int i, int t) { return body(i, t), true; });
  } else {
    static_assert(std::is_invocable_v<Body&, int>, "parallelFor: body takes (int) or (int, int)");
    if constexpr (std::is_same_v<std::invoke_result_t<Body&, int>, bool>)
      detail::parallelForIndices(n, threads, [&](int i, int) { return body(i); });
    else
      detail::parallelForIndices(n, threads, [&](int i, int) { return body(i), true; });
  }
}

}  // namespace blendmap::core
