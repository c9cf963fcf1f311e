// The synthesis steps of hush's commands as values, so that `synthesize`,
// `tradeoff` and `run` compose them instead of copying them: the baseline
// pi_base by method, and pi_MD by the paper's single-start CCP, the
// multi-start CCP, or the constrained form (least C-bar with v_full >= v_min).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "planning/baseline.h"
#include "planning/ccp.h"
#include "planning/constrained.h"
#include "planning/multistart.h"
#include "planning/policy.h"

namespace hush {

// How pi_base is chosen among the policies maximizing v (planning/baseline.h).
enum class BaselineMethod { kGreedy, kLp };
const char* ToString(BaselineMethod method);

struct BaselineSynthesis {
  bool ok = false;            // false: the LP did not converge (message says why)
  std::string message;        // the solver's status and message when !ok
  Policy policy;              // pi_base (empty when !ok)
  double lp_objective = 0.0;  // kLp: the LP optimum of v
  double lp_tolerance = 0.0;  // kLp: Ipopt's tolerance
};

// pi_base by `method`, from the optimal values of SolveMaxReachAvoid.
BaselineSynthesis SynthesizeBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables, const MaxReachAvoid& optimum,
                                     BaselineMethod method);

struct MinDependencyRequest {
  CcpOptions ccp;                   // weights, iterations, subproblem solver, threads
  bool multistart = true;           // false: the paper's entropy start only
  MultiStartOptions starts;         // the starts of the multi-start
  std::optional<double> min_reach;  // constrained form: v_full >= this (needs multistart)
};

struct MinDependencySynthesis {
  MinDependencyResult result;   // the returned pi_MD; ok = false when every start failed
  std::string start;            // the start it came from (entropy for a single start)
  double reach_weight = 0.0;    // the reach weight of the returned solution
  MultiStartResult multistart;  // every start of the returned run (empty: single start)
  std::optional<ConstrainedResult> constraint;  // the search (min_reach only; its run
                                                // is in `multistart`)
  std::vector<std::string> warnings;            // plain words for the user
};

// Called after each CCP iteration (row 0: the start) with the start's index
// (MultiStartNames; 0 for a single start), from the threads the starts run
// on: it must be thread-safe. The constrained form reports nothing.
using CcpProgress = MultiStartProgress;

// pi_MD as `request` asks. max_reach_avoid (the optimum of v) feeds the
// warnings and the constrained form; `baseline` (may be null) seeds the
// baseline start. Throws std::invalid_argument for min_reach without multistart.
MinDependencySynthesis SynthesizeMinDependencyPolicy(const MarkovGame& game,
                                                     const ReachAvoidAnalysis& analysis,
                                                     const TransientTables& tables,
                                                     const MinDependencyRequest& request,
                                                     const Policy* baseline, double max_reach_avoid,
                                                     const CcpProgress& progress = nullptr);

}  // namespace hush
