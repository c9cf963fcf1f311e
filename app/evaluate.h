// `hush evaluate`: one policy of a world executed in the physics and on the
// grid (EvaluateWorld, api/hush.h), the figures side by side on stdout and in
// DIR/report.json, and the expectations of a collision-statistics test.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "api/hush.h"
#include "app/report.h"
#include "app/settings.h"
#include "cluster/cluster.h"

namespace hush {

struct EvaluateOptions {
  std::filesystem::path world;
  std::optional<std::filesystem::path> out;  // report.json, summary.md, the policy
  bool force = false;
  SettingOverrides overrides;  // --single-start, --iterations, --believed-end, ...
  // policy, comm, threads, calibrate, max epochs; episodes from --episodes
  // (default 1000), the seed the world's evaluation.seed (--seed)
  EvaluationRequest request;
  std::vector<std::string> expectations;  // --expect texts
  bool quiet = false;                     // --quiet: no progress bar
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

// Runs the command; prints the table, a `warning: ` line per warning
// (EvaluationWarnings) and the expectations; returns 0, or
// kExitExpectationFailed when an expectation does not hold (each is printed
// with its figure and interval). Throws as
// EvaluateWorld does, OutputError on a bad --out (before any computation).
// Under MPI (`cluster` of more than one rank) the episodes are split over
// the ranks in consecutive ranges and joined on rank 0, which alone prints
// and writes: the figures are those of one process.
int RunEvaluate(const EvaluateOptions& options, Cluster* cluster = nullptr);

}  // namespace hush
