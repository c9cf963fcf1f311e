// ParallelFor: splits [0, count) into contiguous chunks, one per thread. Work
// items must be independent so that results do not depend on the thread count.
// Chunks run on a persistent pool of hardware threads (spinning briefly between
// jobs, so the many short sweeps of a CCP cost no thread start-up); a call made
// while the pool is busy (from another thread, or nested) starts threads of its
// own instead.
//
// Below every other module: planning/'s sweeps and abstraction/'s physics
// rollouts both use it.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace hush {

// The number of hardware threads, read once (glibc reads /sys on every call).
int HardwareThreads();

// Runs task(t) for t in [0, tasks) on the pool's workers and the calling
// thread; returns false, having run nothing, when the pool is busy.
bool RunOnPool(int tasks, const std::function<void(int)>& task);

// threads <= 0 means all hardware threads. body(begin, end) runs once per chunk.
template <typename Body>
void ParallelFor(long long count, int threads, long long min_per_thread, Body&& body) {
  if (threads <= 0) threads = HardwareThreads();
  const long long useful = std::max(1LL, count / std::max(1LL, min_per_thread));
  threads = static_cast<int>(std::min<long long>(threads, useful));
  if (threads <= 1) {
    body(0LL, count);
    return;
  }
  const long long chunk = (count + threads - 1) / threads;
  const int chunks = static_cast<int>((count + chunk - 1) / chunk);
  auto run_chunk = [&body, chunk, count](int t) {
    body(t * chunk, std::min(count, (t + 1) * chunk));
  };
  if (RunOnPool(chunks, run_chunk)) return;
  std::vector<std::thread> pool;
  for (int t = 0; t < chunks; ++t) pool.emplace_back(run_chunk, t);
  for (auto& worker : pool) worker.join();
}

// task(i) for every i in [0, count) on up to `threads` threads (<= 0: all
// hardware threads), each thread taking the next task nobody has taken. For
// a few long tasks of unequal length (the CCP's starts): ParallelFor's
// contiguous chunks would give one thread three starts while the other,
// done with two, waits. Tasks must be independent; threads are started per
// call (the tasks run for seconds or more).
template <typename Task>
void ParallelTasks(int count, int threads, Task&& task) {
  if (threads <= 0) threads = HardwareThreads();
  threads = std::min(threads, count);
  if (threads <= 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) task(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& worker : pool) worker.join();
}

}  // namespace hush
