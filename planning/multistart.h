// Multi-start CCP. The CCP finds a local optimum only, and "fail fast"
// (collide at once, almost no correlation) is a local optimum of
// v - delta l - beta C-bar wherever the map forces coordination. Running the
// procedure from several starts and keeping the best objective guards against
// landing there silently:
//  - entropy:  the paper's initial guess (max v - 0.1 l + 0.1 H, l <= 20);
//  - reach:    a reach-seeking soft policy (max v - 0.04 l + 0.01 H, bounded
//              because the length cost exceeds the entropy a step can earn);
//  - baseline: the baseline policy mixed with 5% uniform;
//  - random-k: seeded random soft policies.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "planning/ccp.h"
#include "planning/policy.h"

namespace hush {

struct MultiStartOptions {
  bool entropy_start = true;
  bool reach_start = true;
  bool baseline_start = true;  // used when a baseline policy is given
  int random_starts = 2;       // K seeded random starts
  std::uint64_t seed = 1;      // random starts' seed
  double baseline_mix = 0.05;  // weight of uniform in the baseline start
  double reach_entropy_weight = 0.01;
  int threads = 0;  // starts run in parallel; 0: all cores
};

struct StartOutcome {
  std::string name;  // entropy | reach | baseline | random-<k>
  MinDependencyResult result;
  double objective = 0.0;  // final reach v - delta l - beta C-bar (-inf if failed)
};

struct MultiStartResult {
  std::vector<StartOutcome> starts;
  int best = -1;                      // index into starts, -1 when every start failed
  std::vector<std::string> warnings;  // plain-language warnings for the user
};

// Called after each CCP iteration of each start (row 0: the start itself)
// with the start's index among MultiStartNames; from the threads the starts
// run on, so it must be thread-safe.
using MultiStartProgress = std::function<void(int start, const CcpIterate& iterate)>;

// The names of the starts SynthesizeMultiStart runs, in order.
std::vector<std::string> MultiStartNames(const MultiStartOptions& starts, bool with_baseline);

// Runs every start's CCP (options.iterations each) and picks the best final
// objective (ties: the earlier start). max_reach_avoid (the optimum of v) is
// used for the warnings.
MultiStartResult SynthesizeMultiStart(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                      const TransientTables& tables, const CcpOptions& options,
                                      const MultiStartOptions& starts, const Policy* baseline,
                                      double max_reach_avoid,
                                      const MultiStartProgress& progress = nullptr);

// Plain-language warnings about one pi_MD result, whichever way it was
// synthesized (single start, multi-start, constrained): the CCP failed, or
// v_full is below half of max_reach_avoid (a 'fail fast' optimum). The fix
// it leads with: more starts after one start (`starts` 1), a lower
// correlation weight when the fail-fast optimum is the best of several.
std::vector<std::string> SynthesisWarnings(const MinDependencyResult& result,
                                           double max_reach_avoid, int starts = 1);

// The warnings of a multi-start result (also filled in by SynthesizeMultiStart):
// every start failed, SynthesisWarnings of the best start, or the paper's
// entropy start ends far below the best start.
std::vector<std::string> MultiStartWarnings(const MultiStartResult& result, double max_reach_avoid);

}  // namespace hush
