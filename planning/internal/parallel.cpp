#include "planning/internal/parallel.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace hush::internal {
namespace {

// Workers wait for a new job on `epoch_`: they spin for a short while (CCP
// sweeps follow each other within microseconds), then sleep on the atomic.
// Every worker checks in on `finished_` after each job, so the caller returns
// only when no worker touches the job any more.
class WorkerPool {
 public:
  WorkerPool() {
    const int workers = HardwareThreads() - 1;
    for (int w = 0; w < workers; ++w) threads_.emplace_back([this] { Work(); });
  }
  ~WorkerPool() {
    stop_.store(true, std::memory_order_relaxed);
    Publish();
    for (auto& thread : threads_) thread.join();
  }

  bool Run(int tasks, const std::function<void(int)>& task) {
    if (threads_.empty() || busy_.exchange(true, std::memory_order_acquire)) return false;
    task_ = &task;
    tasks_ = tasks;
    next_.store(0, std::memory_order_relaxed);
    finished_.store(0, std::memory_order_relaxed);
    Publish();
    Drain();
    const int workers = static_cast<int>(threads_.size());
    while (finished_.load(std::memory_order_acquire) < workers) std::this_thread::yield();
    busy_.store(false, std::memory_order_release);
    return true;
  }

 private:
  // A new epoch; sleeping workers are woken. Both sides use sequentially
  // consistent operations on epoch_ and sleepers_, so either the caller sees
  // the sleeper or the sleeper sees the new epoch before it waits.
  void Publish() {
    epoch_.fetch_add(1);
    if (sleepers_.load() > 0) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      wake_.notify_all();
    }
  }

  void Drain() {
    for (int t = next_.fetch_add(1, std::memory_order_relaxed); t < tasks_;
         t = next_.fetch_add(1, std::memory_order_relaxed)) {
      (*task_)(t);
    }
  }

  void Work() {
    std::uint64_t seen = 0;  // the epoch at construction: no job missed
    while (true) {
      const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      std::uint64_t now = epoch_.load(std::memory_order_acquire);
      while (now == seen && std::chrono::steady_clock::now() < spin_until) {
        now = epoch_.load(std::memory_order_acquire);
      }
      if (now == seen) {
        std::unique_lock<std::mutex> lock(mutex_);
        sleepers_.fetch_add(1);
        wake_.wait(lock, [&] { return epoch_.load() != seen; });
        sleepers_.fetch_sub(1);
        now = epoch_.load(std::memory_order_acquire);
      }
      seen = now;
      if (stop_.load(std::memory_order_relaxed)) return;
      Drain();
      finished_.fetch_add(1, std::memory_order_release);
    }
  }

  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> epoch_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> busy_{false};
  std::atomic<int> next_{0};
  std::atomic<int> finished_{0};
  std::atomic<int> sleepers_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  const std::function<void(int)>* task_ = nullptr;
  int tasks_ = 0;
};

}  // namespace

int HardwareThreads() {
  static const int count = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return count;
}

bool RunOnPool(int tasks, const std::function<void(int)>& task) {
  static WorkerPool pool;
  return pool.Run(tasks, task);
}

}  // namespace hush::internal
