#include "planning/constrained.h"

#include <cmath>
#include <cstdio>

namespace hush {

ConstrainedResult SynthesizeWithMinReach(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                         const TransientTables& tables, const CcpOptions& options,
                                         const MultiStartOptions& starts, const Policy* baseline,
                                         double max_reach_avoid,
                                         const ConstrainedOptions& constraint) {
  ConstrainedResult result;
  auto solve = [&](double weight) {
    CcpOptions weighted = options;
    weighted.reach_weight = weight;
    MultiStartResult run = SynthesizeMultiStart(game, analysis, tables, weighted, starts, baseline,
                                                max_reach_avoid);
    ReachWeightTrial trial{weight, 0.0, 0.0};
    if (run.best >= 0) {
      trial.reach_avoid = run.starts[run.best].result.metrics.reach_avoid;
      trial.total_correlation_bound = run.starts[run.best].result.metrics.total_correlation_bound;
    }
    result.trials.push_back(trial);
    return std::pair{trial, std::move(run)};
  };
  auto feasible = [&](const ReachWeightTrial& t) { return t.reach_avoid >= constraint.min_reach; };

  if (constraint.min_reach > max_reach_avoid) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "v_min = %.4f cannot be met: no policy reaches the goals with probability "
                  "above %.4f",
                  constraint.min_reach, max_reach_avoid);
    result.message = text;
  }

  // Bracket [lo, hi] in the reach weight: lo infeasible, hi feasible.
  const double first = options.reach_weight;
  auto [trial, run] = solve(first);
  double lo = 0.0, hi = 0.0;
  MultiStartResult best_run;
  double best_weight = first;
  ReachWeightTrial best_trial = trial;
  if (feasible(trial)) {
    hi = first;
    best_run = std::move(run);
    // Walk down until infeasible (or tiny).
    double w = first;
    while (true) {
      w *= 0.5;
      if (w < first / constraint.max_reach_weight) {
        lo = 0.0;
        break;
      }
      auto [t, r] = solve(w);
      if (!feasible(t)) {
        lo = w;
        break;
      }
      hi = w;
      best_run = std::move(r);
    }
  } else {
    // Walk up until feasible (or the ceiling).
    lo = first;
    double w = first;
    MultiStartResult highest_run = std::move(run);
    while (true) {
      w *= 2.0;
      if (w > first * constraint.max_reach_weight) break;
      auto [t, r] = solve(w);
      if (t.reach_avoid > best_trial.reach_avoid) {
        best_trial = t;
        best_weight = w;
        highest_run = std::move(r);
      }
      if (feasible(t)) {
        hi = w;
        best_run = std::move(highest_run);
        break;
      }
      lo = w;
    }
    if (hi == 0.0) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "v_min = %.4f was not met: the best pi_MD found (reach weight %.4g) reaches "
                    "the goals with probability %.4f (maximum possible %.4f). Lower v_min or the "
                    "correlation weight.",
                    constraint.min_reach, best_weight, best_trial.reach_avoid, max_reach_avoid);
      if (result.message.empty()) result.message = text;
      result.met = false;
      result.reach_weight = best_weight;
      result.run = std::move(highest_run);
      return result;
    }
  }

  // Bisection in log weight between the infeasible lo and the feasible hi.
  if (lo > 0.0) {
    for (int k = 0; k < constraint.bisections; ++k) {
      const double mid = std::sqrt(lo * hi);
      auto [t, r] = solve(mid);
      if (feasible(t)) {
        hi = mid;
        best_run = std::move(r);
      } else {
        lo = mid;
      }
    }
  }
  result.met = true;
  result.reach_weight = hi;
  result.run = std::move(best_run);
  return result;
}

}  // namespace hush
