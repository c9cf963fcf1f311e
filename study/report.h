// What `hush synthesize` reports: the value every output file is built from,
// and its report.json and timings.json. report.json holds no timing, so it is
// byte-identical for a seed whatever the thread count; timings.json holds the
// seconds.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "abstraction/grid_abstraction.h"
#include "api/policies.h"
#include "planning/baseline.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"
#include "sim/world_file.h"
#include "study/version.h"

namespace hush {

using Json = nlohmann::ordered_json;

struct SynthesisReport {
  const WorldSpec* world = nullptr;
  const GridAbstraction* problem = nullptr;
  MaxReachAvoid optimum;
  BaselineSource baseline_source;
  PolicyFigures baseline;
  MinDependencyRequest request;
  MinDependencySynthesis min_dependency;
  std::optional<PolicyFigures> min_dependency_figures;  // when pi_MD was found
  EvaluationOptions evaluation;
  std::vector<std::string> warnings;  // every warning the run logged
};

// report.json: the world, the game, both policies' figures, the synthesis of
// pi_MD with its CCP trace and starts, the seeds, the warnings.
Json ReportJson(const SynthesisReport& report);

// timings.json: total seconds, per start, per CCP iteration.
Json TimingsJson(const SynthesisReport& report, double total_seconds);

// The JSON of one Monte Carlo estimate (also used by other commands' reports).
Json EstimateJson(const SuccessEstimate& estimate);

// The grid the planner sees: size and bounds, each cell's class and coverage
// fractions, the agents' cells, the collision rule, and the local transition
// matrices of the free cells (given slip, or calibrated with their counts).
Json AbstractionJson(const GridAbstraction& problem);

}  // namespace hush
