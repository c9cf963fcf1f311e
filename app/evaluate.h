// `hush evaluate`: one policy of a world executed in the physics and on the
// grid (EvaluateWorld, api/hush.h), the figures side by side on stdout and in
// DIR/report.json, and the expectations of a collision-statistics test.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "api/hush.h"
#include "app/settings.h"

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

// Runs the command; returns 0, or kExitExpectationFailed when an expectation
// does not hold (each is printed with its figure and interval). Throws as
// EvaluateWorld does, OutputError on a bad --out (before any computation).
int RunEvaluate(const EvaluateOptions& options);

}  // namespace hush
