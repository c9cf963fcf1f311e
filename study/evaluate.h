// One policy of a world executed in the physics and on the grid
// (EvaluateWorld, api/hush.h), over MPI ranks when there are several, the
// figures side by side as a table and in DIR/report.json, and the
// expectations of a collision-statistics test (`hush evaluate`).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "api/hush.h"
#include "cluster/cluster.h"
#include "study/report.h"
#include "study/status.h"

namespace hush {

struct EvaluateOptions {
  std::optional<std::filesystem::path> out;  // report.json, summary.md, the policy
  bool force = false;
  bool wait = false;  // wait for another process writing out instead of refusing
  // Everything about the evaluation: policy, comm, episodes, seed, threads,
  // calibration, max epochs, progress. Empty seed, max_epochs: the world's.
  EvaluationRequest request;
  std::vector<std::string> expectations;  // texts for ParseExpectation
};

struct EvaluateResult {
  // kExpectationFailed when an expectation does not hold; kBadInput on the
  // ranks other than 0 when rank 0 found `out` bad (and threw).
  Status status = Status::kDone;
  std::optional<WorldStatistics> statistics;  // on rank 0
  std::vector<ExpectationResult> checks;      // one per expectation, in order
};

// report.json of `hush evaluate` (and of every sweep job): the request, the
// figures of both sides, the expectations checked, the warnings
// (EvaluationWarnings), the abstraction.
Json EvaluationReport(const WorldSpec& world, const WorldStatistics& statistics,
                      const EvaluationRequest& request,
                      const std::vector<ExpectationResult>& checks);
// summary.md: the figures as a Markdown table, the warnings, and the expectations.
std::string EvaluationSummary(const WorldStatistics& statistics,
                              const std::vector<ExpectationResult>& checks);

// The figures as the table `hush evaluate` prints: physics and grid side by side.
std::string EvaluationTable(const WorldStatistics& statistics);

// Evaluates, and writes `out` when given. Throws as EvaluateWorld does,
// std::invalid_argument on a bad expectation and OutputError on a bad `out`
// (both before any computation). Under MPI (`cluster` of more than one rank)
// the episodes are split over the ranks in consecutive ranges and joined on
// rank 0, which alone writes and holds the statistics: the figures are those
// of one process.
EvaluateResult RunEvaluation(const WorldSpec& world, const EvaluateOptions& options,
                             Cluster* cluster = nullptr);

}  // namespace hush
