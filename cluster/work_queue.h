// Dynamic load balancing over the ranks of a Cluster: tasks of very
// different cost handed out one at a time to whichever worker is free.
//
// Rank 0 runs the coordinator (in the calling thread); every rank, rank 0
// included, runs `workers` worker threads that ask the coordinator for a
// task, run it, and send back its result with the next request. Results go
// to rank 0 only; every rank returns when all tasks are done.
//
// Messages (tags kHelloTag, kRequestTag, kAssignTag + worker):
//   rank r, main thread -> 0   "<workers>"        before any request
//   worker w of rank r -> 0    "<w> <task> <ok>\n<payload>"  (task -1: none yet)
//   0 -> worker w of rank r    "<task>" or "stop"
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "cluster/cluster.h"

namespace hush {

struct TaskResult {
  std::size_t task = 0;
  bool ok = false;      // false: the task threw; payload is the message
  std::string payload;  // what the task returned
  int rank = 0;         // where it ran
};

struct WorkQueueOptions {
  int workers = 1;  // worker threads on this rank (each rank chooses its own)
  // Called on rank 0 in the coordinator thread as each task finishes, with
  // the count finished so far (of this run).
  std::function<void(const TaskResult&, std::size_t finished)> on_result;
};

// Runs every task of `order` (task numbers, handed out in that order) with
// `run`, which may be called concurrently from the worker threads of every
// rank and returns the task's payload; an exception it throws makes the
// task's result not ok (the others still run). Call it on every rank with
// the same `order`. Returns the results by task number on rank 0 (a task not
// in `order` has none), nothing elsewhere.
std::vector<TaskResult> RunTasks(Cluster& cluster, const std::vector<std::size_t>& order,
                                 const std::function<std::string(std::size_t task)>& run,
                                 const WorkQueueOptions& options);

}  // namespace hush
