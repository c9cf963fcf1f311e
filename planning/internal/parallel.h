// ParallelFor: splits [0, count) into contiguous chunks, one per thread. Work
// items must be independent so that results do not depend on the thread count.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace hush::internal {

// The number of hardware threads, read once (glibc reads /sys on every call).
inline int HardwareThreads() {
  static const int count = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return count;
}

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
  std::vector<std::thread> pool;
  const long long chunk = (count + threads - 1) / threads;
  for (int t = 0; t < threads; ++t) {
    const long long begin = t * chunk;
    const long long end = std::min(count, begin + chunk);
    if (begin >= end) break;
    pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  for (auto& worker : pool) worker.join();
}

}  // namespace hush::internal
