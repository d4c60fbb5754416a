#include "engine/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace beams {
namespace {

TEST(ThreadPool, ResolveThreads) {
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_EQ(ResolveThreads(0), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(ThreadPool(0).threads(), ResolveThreads(0));
}

// every index exactly once, on a worker named in [0, threads), for 0, 1 and many indices.
TEST(ThreadPool, ForVisitsEveryIndexOnce) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    for (size_t count : {size_t{0}, size_t{1}, size_t{2}, size_t{7}, size_t{1000}}) {
      std::vector<std::atomic<int>> seen(count);
      std::atomic<bool> worker_in_range{true};
      pool.For(count, [&](size_t i, int w) {
        seen[i].fetch_add(1);
        if (w < 0 || w >= threads) worker_in_range = false;
      });
      for (size_t i = 0; i < count; ++i) EXPECT_EQ(seen[i].load(), 1) << threads << " threads, index " << i;
      EXPECT_TRUE(worker_in_range.load());
    }
  }
}

// loops back to back (the workers still polling) and loops apart (the workers asleep): each
// returns only once all of its work is done, and the pool ends cleanly in either state.
TEST(ThreadPool, LoopsBackToBackAndAfterASleep) {
  ThreadPool pool(2);
  std::atomic<long> sum{0};
  long expected = 0;
  for (int round = 0; round < 2000; ++round) {
    const size_t count = 1 + static_cast<size_t>(round % 5);
    pool.For(count, [&](size_t i, int) { sum.fetch_add(static_cast<long>(i) + 1); });
    expected += static_cast<long>(count * (count + 1) / 2);
    ASSERT_EQ(sum.load(), expected) << "round " << round;
    // now and then longer than a worker polls before it sleeps.
    if (round % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ThreadPool idle(3);  // destroyed with its workers asleep or still polling
}

// two workers run at once: a loop of 2 indices where each waits for the other finishes only
// when both run concurrently (a pool that ran them one after the other would time out).
TEST(ThreadPool, TwoThreadsRunConcurrently) {
  ThreadPool pool(2);
  std::atomic<int> arrived{0};
  std::atomic<bool> met{true};
  pool.For(2, [&](size_t, int) {
    arrived.fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (arrived.load() < 2)
      if (std::chrono::steady_clock::now() > until) {
        met = false;
        return;
      }
  });
  EXPECT_TRUE(met.load());
}

}  // namespace
}  // namespace beams
