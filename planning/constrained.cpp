#include "planning/constrained.h"

#include <cmath>
#include <cstdio>
#include <functional>

namespace hush {
namespace {

ReachWeightTrial TrialOf(double weight, const MultiStartResult& run) {
  ReachWeightTrial trial;
  trial.reach_weight = weight;
  if (run.best >= 0) {
    trial.reach_avoid = run.starts[run.best].result.metrics.reach_avoid;
    trial.total_correlation_bound = run.starts[run.best].result.metrics.total_correlation_bound;
  }
  for (const StartOutcome& s : run.starts) {
    trial.starts.push_back({s.name, std::isfinite(s.objective), s.objective,
                            s.result.metrics.reach_avoid,
                            s.result.metrics.total_correlation_bound});
  }
  return trial;
}

const PolicyMetrics& MetricsOf(const MultiStartResult& run, int start) {
  return run.starts[start].result.metrics;
}

// The start of `run` of least C-bar among those with v_full >= v_min (failed
// starts excluded); -1 when there is none.
int LeastCorrelatedMeeting(const MultiStartResult& run, double v_min) {
  int pick = -1;
  for (int i = 0; i < static_cast<int>(run.starts.size()); ++i) {
    const PolicyMetrics& m = MetricsOf(run, i);
    if (!std::isfinite(run.starts[i].objective) || m.reach_avoid < v_min) continue;
    if (pick < 0 || m.total_correlation_bound < MetricsOf(run, pick).total_correlation_bound) {
      pick = i;
    }
  }
  return pick;
}

// The start of `run` of largest v_full; -1 when every start failed.
int ReachingMost(const MultiStartResult& run) {
  int pick = -1;
  for (int i = 0; i < static_cast<int>(run.starts.size()); ++i) {
    if (!std::isfinite(run.starts[i].objective)) continue;
    if (pick < 0 || MetricsOf(run, i).reach_avoid > MetricsOf(run, pick).reach_avoid) pick = i;
  }
  return pick;
}

// A (reach weight, start) result that may be returned, with its trial's run.
struct Candidate {
  double reach_weight = 0.0;
  int start = -1;  // index into run.starts; -1: none yet
  MultiStartResult run;
  const PolicyMetrics& metrics() const { return MetricsOf(run, start); }
};

// The search's return value from its candidate.
ConstrainedResult Returned(ConstrainedResult result, Candidate candidate, double max_reach_avoid) {
  result.reach_weight = candidate.reach_weight;
  result.run = std::move(candidate.run);
  result.run.best = candidate.start;
  result.run.warnings =
      candidate.start >= 0
          ? SynthesisWarnings(result.run.starts[candidate.start].result, max_reach_avoid)
          : MultiStartWarnings(result.run, max_reach_avoid);
  return result;
}

// The search on the reach weight: from `first`, by factors of 2 down while
// trials meet v_min (up while they do not) to the boundary, which is then
// bisected in log weight. `solve` runs the trial at a weight and says whether
// it met v_min. Returns whether some trial did.
bool SearchReachWeight(double first, const ConstrainedOptions& constraint,
                       const std::function<bool(double)>& solve) {
  // Bracket [lo, hi] in the reach weight: lo infeasible, hi feasible.
  double lo = 0.0, hi = 0.0;
  if (solve(first)) {
    hi = first;
    for (double w = 0.5 * first; w >= first / constraint.max_reach_weight; w *= 0.5) {
      if (!solve(w)) {
        lo = w;
        break;
      }
      hi = w;
    }
  } else {
    lo = first;
    for (double w = 2.0 * first; w <= first * constraint.max_reach_weight; w *= 2.0) {
      if (solve(w)) {
        hi = w;
        break;
      }
      lo = w;
    }
    if (hi == 0.0) return false;
  }
  // Bisection in log weight between the infeasible lo and the feasible hi.
  if (lo > 0.0) {
    for (int k = 0; k < constraint.bisections; ++k) {
      const double mid = std::sqrt(lo * hi);
      if (solve(mid)) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
  }
  return true;
}

}  // namespace

ConstrainedResult SynthesizeWithMinReach(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                         const TransientTables& tables, const CcpOptions& options,
                                         const MultiStartOptions& starts, const Policy* baseline,
                                         double max_reach_avoid,
                                         const ConstrainedOptions& constraint) {
  ConstrainedResult result;
  const double v_min = constraint.min_reach;
  if (v_min > max_reach_avoid) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "v_min = %.4f cannot be met: no policy reaches the goals with probability "
                  "above %.4f (the maximum reach-avoid probability)",
                  v_min, max_reach_avoid);
    result.message = text;
    return result;
  }

  // Of every trial's starts keep the least correlated one meeting v_min, and
  // until one does, the one reaching the most.
  Candidate feasible, highest;
  auto solve = [&](double weight) {
    CcpOptions weighted = options;
    weighted.reach_weight = weight;
    MultiStartResult run =
        SynthesizeMultiStart(game, analysis, tables, weighted, starts, baseline, max_reach_avoid);
    result.trials.push_back(TrialOf(weight, run));
    const int pick = LeastCorrelatedMeeting(run, v_min);
    if (pick >= 0) {
      if (feasible.start < 0 || MetricsOf(run, pick).total_correlation_bound <
                                    feasible.metrics().total_correlation_bound) {
        feasible = {weight, pick, std::move(run)};
      }
    } else if (feasible.start < 0) {
      const int reach = ReachingMost(run);
      // The first run is kept even when every start failed, to show them.
      if (highest.run.starts.empty() ||
          (reach >= 0 && (highest.start < 0 ||
                          MetricsOf(run, reach).reach_avoid > highest.metrics().reach_avoid))) {
        highest = {weight, reach, std::move(run)};
      }
    }
    return pick >= 0;
  };

  if (SearchReachWeight(options.reach_weight, constraint, solve)) {
    result.met = true;
    return Returned(std::move(result), std::move(feasible), max_reach_avoid);
  }
  char text[320];
  const double best_v = highest.start >= 0 ? highest.metrics().reach_avoid : 0.0;
  std::snprintf(text, sizeof text,
                "v_min = %.4f was not met: the best pi_MD found (reach weight %.4g) reaches "
                "the goals with probability %.4f (maximum possible %.4f). Lower v_min or the "
                "correlation weight.",
                v_min, highest.reach_weight, best_v, max_reach_avoid);
  result.message = text;
  return Returned(std::move(result), std::move(highest), max_reach_avoid);
}

}  // namespace hush
