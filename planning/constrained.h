// The constrained form of pi_MD synthesis: minimize C-bar subject to
// v_full >= v_min, by an outer search on the reach weight with the
// (multi-start) CCP inside. For fixed length and correlation weights a larger
// reach weight buys reach with correlation, so the smallest reach weight whose
// solution meets v_min gives the least correlated policy that does.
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

struct ReachWeightTrial {
  double reach_weight = 0.0;
  double reach_avoid = 0.0;
  double total_correlation_bound = 0.0;
};

struct ConstrainedResult {
  bool met = false;          // a feasible solution was found
  double reach_weight = 0.0; // of the returned solution
  MultiStartResult run;      // the returned solution's multi-start run
  std::vector<ReachWeightTrial> trials;
  std::string message;       // plain words, e.g. why the constraint cannot be met
};

// options.reach_weight is the first trial. When no weight up to
// max_reach_weight meets v_min the result has met = false and holds the trial
// with the largest v_full.
ConstrainedResult SynthesizeWithMinReach(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                         const TransientTables& tables, const CcpOptions& options,
                                         const MultiStartOptions& starts, const Policy* baseline,
                                         double max_reach_avoid,
                                         const ConstrainedOptions& constraint);

}  // namespace hush
