#include "base/parallel.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace hush {
namespace {

// Workers wait for a new job on `job_`: they spin for a short while (CCP
// sweeps follow each other within microseconds), then sleep on the atomic.
// Tasks are claimed one by one with a compare-and-swap on `job_`, which holds
// the job's epoch, task count and next unclaimed task, so a claim can only
// succeed on the job in progress. The caller claims tasks too and returns once
// every task is done: a worker that wakes late (its core busy with another
// process) finds nothing left and costs the caller nothing.
class WorkerPool {
 public:
  WorkerPool() {
    const int workers = HardwareThreads() - 1;
    for (int w = 0; w < workers; ++w) threads_.emplace_back([this] { Work(); });
  }
  ~WorkerPool() {
    stop_.store(true, std::memory_order_relaxed);
    Publish(0);
    for (auto& thread : threads_) thread.join();
  }

  bool Run(int tasks, const std::function<void(int)>& task) {
    if (threads_.empty() || tasks > kMaxTasks || busy_.exchange(true, std::memory_order_acquire)) {
      return false;
    }
    task_ = &task;
    done_.store(0, std::memory_order_relaxed);
    Publish(tasks);
    Drain();
    while (done_.load(std::memory_order_acquire) < tasks) std::this_thread::yield();
    busy_.store(false, std::memory_order_release);
    return true;
  }

 private:
  // job_ layout: epoch << 32 | tasks << 16 | next task.
  static constexpr int kMaxTasks = 0xffff;
  static std::uint64_t Epoch(std::uint64_t job) { return job >> 32; }
  static int Tasks(std::uint64_t job) { return static_cast<int>((job >> 16) & 0xffff); }
  static int Next(std::uint64_t job) { return static_cast<int>(job & 0xffff); }

  // A new job of `tasks` tasks; sleeping workers are woken. Both sides use
  // sequentially consistent operations on job_ and sleepers_, so either the
  // caller sees the sleeper or the sleeper sees the new epoch before it waits.
  void Publish(int tasks) {
    job_.store((Epoch(job_.load()) + 1) << 32 | static_cast<std::uint64_t>(tasks) << 16);
    if (sleepers_.load() > 0) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      wake_.notify_all();
    }
  }

  // Claims and runs tasks of the job in progress until none is left. A
  // successful claim keeps the job (and task_) alive until its task is done.
  void Drain() {
    std::uint64_t job = job_.load(std::memory_order_acquire);
    while (Next(job) < Tasks(job)) {
      if (!job_.compare_exchange_weak(job, job + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        continue;
      }
      (*task_)(Next(job));
      done_.fetch_add(1, std::memory_order_release);
      job = job_.load(std::memory_order_acquire);
    }
  }

  void Work() {
    std::uint64_t seen = 0;  // the epoch at construction: no job missed
    while (true) {
      const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      std::uint64_t now = Epoch(job_.load(std::memory_order_acquire));
      while (now == seen && std::chrono::steady_clock::now() < spin_until) {
        now = Epoch(job_.load(std::memory_order_acquire));
      }
      if (now == seen) {
        std::unique_lock<std::mutex> lock(mutex_);
        sleepers_.fetch_add(1);
        wake_.wait(lock, [&] { return Epoch(job_.load()) != seen; });
        sleepers_.fetch_sub(1);
        now = Epoch(job_.load(std::memory_order_acquire));
      }
      seen = now;
      if (stop_.load(std::memory_order_relaxed)) return;
      Drain();
    }
  }

  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> job_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> busy_{false};
  std::atomic<int> done_{0};
  std::atomic<int> sleepers_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  const std::function<void(int)>* task_ = nullptr;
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

}  // namespace hush
