// The figures hush reports for one joint policy on one game: the exact
// full-communication metrics (v_full, l_full, C-bar), the lower bounds of
// Theorems 1-3, and Monte Carlo success rates under full communication, no
// communication (Algorithm 1), geometric loss, and intermittent communication
// (Algorithm 2) for each dropout probability q.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "planning/execution.h"
#include "planning/occupancy.h"
#include "planning/policy.h"

namespace hush {

struct EvaluationOptions {
  std::vector<double> q = {0.0, 0.5, 1.0};  // dropout probabilities for Algorithm 2
  double loss_probability = 0.1;            // p per step (Theorem 2, geometric loss)
  RolloutOptions rollouts;                  // episodes, seed, threads, believed end
};

struct PolicyFigures {
  PolicyMetrics metrics;  // exact, full communication
  // v_full with every swap a collision (the same game WithSwapCollisions),
  // for a game whose rule does not count swaps (the paper's same-cell rule);
  // empty where the game counts them (then it is metrics.reach_avoid).
  std::optional<double> reach_avoid_swaps_counted;
  double imaginary_play_bound = 0.0;          // Theorem 1
  double geometric_loss_bound = 0.0;          // Theorem 2 at loss_probability
  std::vector<double> intermittent_bound;     // Theorem 3, per q
  std::vector<SuccessEstimate> intermittent;  // Algorithm 2, per q (q = 0, 1: full_comm, no_comm)
  SuccessEstimate no_comm;
  SuccessEstimate full_comm;
  SuccessEstimate geometric_loss;
};

// Called after each Monte Carlo figure of the q list (q, its estimate).
using EvaluationProgress = std::function<void(double q, const SuccessEstimate& estimate)>;

// Computes every figure. Monte Carlo figures depend on options.rollouts.seed
// only, never on the thread count.
PolicyFigures ComputePolicyFigures(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                   const Policy& policy, const EvaluationOptions& options,
                                   const EvaluationProgress& progress = nullptr);

}  // namespace hush
