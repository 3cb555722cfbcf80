// parallelFor (core/util/parallel_for.h): every index runs exactly once whatever the thread count, thread 0 is the
// calling thread, returning false stops the loop, an exception reaches the caller after every thread joined.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/util/parallel_for.h"

namespace blendmap::core {
namespace {

TEST(ParallelFor, EveryIndexRunsOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 8}) {
    for (int n : {0, 1, 2, 7, 1000}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(n));
      std::atomic<int> maxThread{0};
      parallelFor(n, threads, [&](int i, int t) {
        runs[i].fetch_add(1);
        int seen = maxThread.load();
        while (t > seen && !maxThread.compare_exchange_weak(seen, t)) {
        }
      });
      for (int i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "n " << n << " threads " << threads << " i " << i;
      EXPECT_LT(maxThread.load(), std::max(1, std::min(threads, n))) << "thread indices are 0 .. threads - 1";
    }
  }
}

TEST(ParallelFor, ThreadZeroIsTheCallingThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> wrong{0};
  parallelFor(200, 4, [&](int, int t) {
    if ((std::this_thread::get_id() == caller) != (t == 0)) ++wrong;
  });
  EXPECT_EQ(wrong.load(), 0);
  // Serially everything runs on the caller.
  parallelFor(5, 1, [&](int, int t) {
    if (std::this_thread::get_id() != caller || t != 0) ++wrong;
  });
  EXPECT_EQ(wrong.load(), 0);
}

TEST(ParallelFor, FalseStopsTheLoop) {
  for (int threads : {1, 3}) {
    std::atomic<int> ran{0};
    parallelFor(100000, threads, [&](int i) {
      ++ran;
      // Later items are slow, so the other threads take only a few before they see the stop.
      if (i > 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return i < 10;
    });
    if (threads == 1)
      EXPECT_EQ(ran.load(), 11) << "index 10 returns false: nothing after it";
    else
      EXPECT_TRUE(ran.load() >= 11 && ran.load() < 1000) << ran.load() << " items ran";
  }
}

TEST(ParallelFor, AnExceptionReachesTheCaller) {
  for (int threads : {1, 4}) {
    std::atomic<int> ran{0};
    try {
      parallelFor(10000, threads, [&](int i) {
        ++ran;
        if (i == 5) throw std::runtime_error("item 5 failed");
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 5 failed");
    }
    EXPECT_LT(ran.load(), 10000) << "the loop stopped";
  }
}

TEST(ParallelFor, ResolveThreads) {
  EXPECT_EQ(resolveThreads(3), 3);
  EXPECT_EQ(resolveThreads(300, 64), 64);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  EXPECT_EQ(resolveThreads(0), std::max(1, cores));
  EXPECT_EQ(resolveThreads(0, 1), 1);
}

}  // namespace
}  // namespace blendmap::core
