#include "cluster/work_queue.h"

#include <exception>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hush {
namespace {

constexpr int kHelloTag = 1;
constexpr int kRequestTag = 2;
constexpr int kAssignTag = 16;  // + the worker's number on its rank
constexpr long long kNoTask = -1;
constexpr char kStop[] = "stop";

struct Request {
  int worker = 0;
  long long task = kNoTask;  // the task just finished
  bool ok = false;
  std::string payload;
};

std::string Encode(const Request& request) {
  return std::to_string(request.worker) + " " + std::to_string(request.task) + " " +
         (request.ok ? "1" : "0") + "\n" + request.payload;
}

Request Decode(const std::string& bytes) {
  const std::size_t newline = bytes.find('\n');
  std::istringstream head(bytes.substr(0, newline));
  Request request;
  int ok = 0;
  if (newline == std::string::npos || !(head >> request.worker >> request.task >> ok)) {
    throw std::runtime_error("work queue: a malformed request");
  }
  request.ok = ok != 0;
  request.payload = bytes.substr(newline + 1);
  return request;
}

// One worker thread: asks for tasks until told to stop.
void Work(Cluster& cluster, int worker, const std::function<std::string(std::size_t)>& run) {
  Request request{worker, kNoTask, false, {}};
  for (;;) {
    cluster.Send(0, kRequestTag, Encode(request));
    const std::string reply = Receive(cluster, kAssignTag + worker).bytes;
    if (reply == kStop) return;
    const std::size_t task = std::stoull(reply);
    request.task = static_cast<long long>(task);
    try {
      request.payload = run(task);
      request.ok = true;
    } catch (const std::exception& error) {
      request.payload = error.what();
      request.ok = false;
    }
  }
}

// Rank 0's coordinator: hands out `order` and collects the results.
std::vector<TaskResult> Coordinate(Cluster& cluster, const std::vector<std::size_t>& order,
                                   const WorkQueueOptions& options) {
  int workers = 0;
  for (int r = 0; r < cluster.size(); ++r) workers += std::stoi(Receive(cluster, kHelloTag).bytes);
  std::size_t max_task = 0;
  for (std::size_t task : order) max_task = std::max(max_task, task + 1);
  std::vector<TaskResult> results(max_task);
  std::size_t next = 0, finished = 0;
  int stopped = 0;
  while (stopped < workers) {
    const ClusterMessage message = Receive(cluster, kRequestTag);
    const Request request = Decode(message.bytes);
    if (request.task != kNoTask) {
      TaskResult& result = results.at(static_cast<std::size_t>(request.task));
      result = {static_cast<std::size_t>(request.task), request.ok, request.payload, message.from};
      ++finished;
      if (options.on_result) options.on_result(result, finished);
    }
    const std::string reply = next < order.size() ? std::to_string(order[next++]) : kStop;
    if (reply == kStop) ++stopped;
    cluster.Send(message.from, kAssignTag + request.worker, reply);
  }
  return results;
}

}  // namespace

std::vector<TaskResult> RunTasks(Cluster& cluster, const std::vector<std::size_t>& order,
                                 const std::function<std::string(std::size_t)>& run,
                                 const WorkQueueOptions& options) {
  if (options.workers < 1) throw std::invalid_argument("work queue: workers must be >= 1");
  cluster.Send(0, kHelloTag, std::to_string(options.workers));
  std::vector<std::jthread> threads;
  for (int w = 0; w < options.workers; ++w) {
    threads.emplace_back([&cluster, &run, w] { Work(cluster, w, run); });
  }
  std::vector<TaskResult> results;
  if (cluster.rank() == 0) results = Coordinate(cluster, order, options);
  return results;  // the workers are joined here
}

}  // namespace hush
