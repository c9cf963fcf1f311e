// The constrained form of pi_MD synthesis: minimize C-bar subject to
// v_full >= v_min, by an outer search on the reach weight with the
// (multi-start) CCP inside. For fixed length and correlation weights a larger
// reach weight buys reach with correlation, so the search looks for the
// smallest reach weight at which some start meets v_min; of every (weight,
// start) result it sees it returns the least correlated one that meets v_min.
#pragma once

#include <string>
#include <vector>

#include "planning/multistart.h"

namespace hush {

struct ConstrainedOptions {
  double min_reach = 0.95;           // v_min, absolute
  double max_reach_weight = 1024.0;  // search ceiling (relative to the start weight)
  int bisections = 10;               // halvings of the log-weight bracket
};

// One start's result in a trial of the search.
struct TrialStart {
  std::string name;                      // entropy | reach | baseline | random-<k>
  bool ok = false;                       // false: the start's CCP failed
  double objective = 0.0;                // reach_weight v - delta l - beta C-bar
  double reach_avoid = 0.0;              // v_full
  double total_correlation_bound = 0.0;  // C-bar
};

struct ReachWeightTrial {
  double reach_weight = 0.0;
  double reach_avoid = 0.0;              // v_full of the best-objective start (0: all failed)
  double total_correlation_bound = 0.0;  // C-bar of the best-objective start
  std::vector<TrialStart> starts;        // every start, in the multi-start's order
};

struct ConstrainedResult {
  bool met = false;           // a solution with v_full >= v_min was found
  double reach_weight = 0.0;  // of the returned solution
  // The multi-start run of the returned solution's trial; run.best is the
  // returned start (not necessarily the best objective of that trial), and
  // run.warnings are SynthesisWarnings of it. Empty when nothing was searched.
  MultiStartResult run;
  std::vector<ReachWeightTrial> trials;  // in the order they were run
  std::string message;                   // plain words, e.g. why the constraint cannot be met
};

// options.reach_weight is the first trial. Returns the (weight, start) result
// of least C-bar with v_full >= v_min among all trials. When v_min exceeds
// max_reach_avoid it returns at once (met = false, no trials, empty run, a
// message). When no weight up to max_reach_weight meets v_min the result has
// met = false and holds the start with the largest v_full.
ConstrainedResult SynthesizeWithMinReach(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                         const TransientTables& tables, const CcpOptions& options,
                                         const MultiStartOptions& starts, const Policy* baseline,
                                         double max_reach_avoid,
                                         const ConstrainedOptions& constraint);

}  // namespace hush
