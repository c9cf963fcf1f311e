#include "base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace hush {
namespace {

// Every index of [0, count) is visited exactly once, for any thread count.
void ExpectEachIndexOnce(long long count, int threads, long long min_per_thread) {
  std::vector<std::atomic<int>> hits(count);
  ParallelFor(count, threads, min_per_thread, [&](long long begin, long long end) {
    for (long long k = begin; k < end; ++k) hits[k].fetch_add(1);
  });
  for (long long k = 0; k < count; ++k) ASSERT_EQ(hits[k].load(), 1) << "index " << k;
}

TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (int threads : {0, 1, 2, 3, 7}) {
    for (long long count : {0LL, 1LL, 2LL, 5LL, 341LL, 10000LL}) {
      ExpectEachIndexOnce(count, threads, 1);
      ExpectEachIndexOnce(count, threads, 64);
    }
  }
}

// Thousands of short jobs back to back: the pattern of a CCP, where a lost
// wake-up of a pool worker would hang.
TEST(ParallelFor, ManyShortJobsInARow) {
  long long total = 0;
  for (int job = 0; job < 20000; ++job) {
    std::atomic<long long> sum{0};
    ParallelFor(8, 2, 1, [&](long long begin, long long end) {
      for (long long k = begin; k < end; ++k) sum.fetch_add(k);
    });
    total += sum.load();
    if (job % 5000 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(total, 20000LL * 28);
}

TEST(ParallelFor, NestedAndConcurrentCallsComplete) {
  // Nested: the inner call finds the pool busy and starts threads of its own.
  std::atomic<long long> nested{0};
  ParallelFor(4, 2, 1, [&](long long begin, long long end) {
    for (long long k = begin; k < end; ++k) {
      ParallelFor(100, 2, 1, [&](long long b, long long e) { nested.fetch_add(e - b); });
    }
  });
  EXPECT_EQ(nested.load(), 400);

  // Concurrent: two threads issue jobs at the same time.
  std::atomic<long long> concurrent{0};
  auto issue = [&] {
    for (int job = 0; job < 2000; ++job) {
      ParallelFor(16, 2, 1, [&](long long b, long long e) { concurrent.fetch_add(e - b); });
    }
  };
  std::thread first(issue);
  std::thread second(issue);
  first.join();
  second.join();
  EXPECT_EQ(concurrent.load(), 2 * 2000 * 16);
}

TEST(ParallelTasks, RunsEveryTaskOnce) {
  for (int threads : {0, 1, 2, 3, 7}) {
    for (int count : {0, 1, 2, 5, 40}) {
      std::vector<std::atomic<int>> hits(count);
      ParallelTasks(count, threads, [&](int i) { hits[i].fetch_add(1); });
      for (int i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << threads << " " << i;
    }
  }
}

// While the first task runs, the other thread takes every other task: the
// first waits for all of them (with contiguous chunks, tasks 1 and 2 would
// be its own, after it, and the wait would time out).
TEST(ParallelTasks, AnotherThreadTakesTheRestWhileOneTaskRuns) {
  constexpr int kTasks = 5;
  std::atomic<int> others_done{0};
  bool waited_for_all = false;
  ParallelTasks(kTasks, 2, [&](int i) {
    if (i > 0) {
      others_done.fetch_add(1);
      return;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (others_done.load() < kTasks - 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    waited_for_all = others_done.load() == kTasks - 1;
  });
  EXPECT_TRUE(waited_for_all);
}

}  // namespace
}  // namespace hush
