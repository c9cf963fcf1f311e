// The work queue on in-process ranks played by threads: every task runs once,
// the results reach rank 0, failures are reported and do not stop the rest.
#include "cluster/work_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

// Runs RunTasks on `ranks` in-process ranks with `workers` threads each;
// returns rank 0's results.
std::vector<hush::TaskResult> RunOnRanks(int ranks, int workers,
                                         const std::vector<std::size_t>& order,
                                         const std::function<std::string(std::size_t)>& run) {
  auto cluster = hush::InProcessCluster(ranks);
  std::vector<hush::TaskResult> results;
  std::vector<std::jthread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      auto got = hush::RunTasks(*cluster[r], order, run, {.workers = workers, .on_result = {}});
      if (r == 0)
        results = std::move(got);
      else
        EXPECT_TRUE(got.empty());
    });
  }
  threads.clear();  // joins
  return results;
}

std::vector<std::size_t> Tasks(std::size_t n) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = n - 1 - i;
  return order;
}

TEST(WorkQueue, EveryTaskRunsOnceAndItsResultReachesRankZero) {
  std::vector<std::atomic<int>> runs(40);
  const auto results = RunOnRanks(3, 2, Tasks(40), [&](std::size_t task) {
    ++runs[task];
    std::this_thread::sleep_for(std::chrono::microseconds(100 * (task % 7)));
    return std::to_string(task * task + 7);
  });
  ASSERT_EQ(results.size(), 40u);
  std::vector<int> ran_on(3, 0);
  for (std::size_t t = 0; t < 40; ++t) {
    EXPECT_EQ(runs[t].load(), 1) << t;
    EXPECT_TRUE(results[t].ok);
    EXPECT_EQ(results[t].task, t);
    EXPECT_EQ(results[t].payload, std::to_string(t * t + 7));
    ++ran_on.at(static_cast<std::size_t>(results[t].rank));
  }
  // Six workers on 40 sleeping tasks: every rank gets some.
  for (int count : ran_on) EXPECT_GT(count, 0);
}

TEST(WorkQueue, AFailingTaskIsReportedAndTheOthersStillRun) {
  const auto results = RunOnRanks(2, 1, Tasks(10), [](std::size_t task) -> std::string {
    if (task == 4) throw std::runtime_error("task four broke");
    return std::to_string(task);
  });
  ASSERT_EQ(results.size(), 10u);
  for (std::size_t t = 0; t < 10; ++t) {
    EXPECT_EQ(results[t].ok, t != 4) << t;
  }
  EXPECT_EQ(results[4].payload, "task four broke");
}

TEST(WorkQueue, TasksAreHandedOutInTheOrderGiven) {
  std::vector<std::size_t> started;
  std::mutex mutex;
  RunOnRanks(1, 1, {3, 0, 2}, [&](std::size_t task) {
    std::lock_guard lock(mutex);
    started.push_back(task);
    return std::string();
  });
  EXPECT_EQ(started, (std::vector<std::size_t>{3, 0, 2}));
}

TEST(WorkQueue, NoTasksStillReturns) {
  EXPECT_TRUE(RunOnRanks(2, 2, {}, [](std::size_t) { return std::string(); }).empty());
}

TEST(WorkQueue, PayloadsMayHoldAnyBytes) {
  const std::string bytes("a\nb\0c 1 2\n", 10);
  const auto results = RunOnRanks(2, 1, Tasks(3), [&](std::size_t) { return bytes; });
  for (const auto& r : results) EXPECT_EQ(r.payload, bytes);
}

}  // namespace

namespace {

// PrepareOnRoot on two in-process ranks; returns each rank's answer
// (-1: it threw).
std::vector<int> PrepareOnTwoRanks(bool fail) {
  auto cluster = hush::InProcessCluster(2);
  std::vector<int> answers(2, 0);
  std::vector<std::jthread> threads;
  for (int r = 0; r < 2; ++r) {
    threads.emplace_back([&, r] {
      try {
        answers[r] = hush::PrepareOnRoot(*cluster[r], 8,
                                         [&] {
                                           EXPECT_EQ(r, 0);  // rank 0 alone prepares
                                           if (fail) throw std::runtime_error("bad --out");
                                         })
                         ? 1
                         : 0;
      } catch (const std::runtime_error&) {
        answers[r] = -1;
      }
    });
  }
  threads.clear();
  return answers;
}

TEST(PrepareOnRoot, EveryRankGoesOnWhenRankZeroPrepared) {
  EXPECT_EQ(PrepareOnTwoRanks(false), (std::vector<int>{1, 1}));
}

TEST(PrepareOnRoot, WhenRankZeroFailsItThrowsAndTheOthersStop) {
  EXPECT_EQ(PrepareOnTwoRanks(true), (std::vector<int>{-1, 0}));
}

}  // namespace
