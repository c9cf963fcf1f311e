#include "planning/occupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "planning/internal/fast_math.h"
#include "planning/internal/transient_chain.h"
#include "planning/transition_kernel.h"

namespace hush {

PolicyRowFn RowsOf(const Policy& policy) {
  return [&policy](int s, std::span<double> row) {
    if (policy.HasRow(s)) {
      policy.DenseRow(s, row);
    } else {
      for (double& p : row) p = 1.0 / static_cast<double>(row.size());
    }
  };
}

int NeverEndingState(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                     const PolicyRowFn& policy, int threads) {
  internal::TransientChainSolver chain(game, analysis);
  chain.SetPolicy(policy, threads);
  const long long slot = chain.NeverEndingSlot();
  return slot >= 0 ? analysis.transient[slot] : -1;
}

std::vector<double> TransientVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    const PolicyRowFn& policy, int threads) {
  internal::TransientChainSolver chain(game, analysis);
  chain.SetPolicy(policy, threads);
  // An improper policy (deterministic moves) would only stall the solver.
  const long long never = chain.NeverEndingSlot();
  if (never >= 0) throw ImproperPolicyError(game, analysis.transient[never]);
  return chain.Visits();
}

std::vector<double> TransientVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    std::span<const double> policy, int threads) {
  return TransientVisits(game, analysis, DenseRows(game, analysis, policy), threads);
}

OccupancyMeasure ComputeOccupancy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                  const PolicyRowFn& policy) {
  return OccupancyFromVisits(game, analysis, policy, TransientVisits(game, analysis, policy));
}

std::vector<std::vector<double>> LocalOccupancies(const MarkovGame& game,
                                                  const ReachAvoidAnalysis& analysis,
                                                  const PolicyRowFn& policy,
                                                  const OccupancyMeasure& occupancy) {
  const int agents = game.num_agents();
  std::vector<std::vector<double>> local(agents);
  for (int i = 0; i < agents; ++i) {
    local[i].assign(
        static_cast<size_t>(game.agent(i).num_states()) * (game.agent(i).num_actions() + 1), 0.0);
  }
  std::vector<double> row(game.num_joint_actions());
  std::vector<int> locals(agents);
  for (int s : analysis.transient) {
    const double visits = occupancy.state_visits[s];
    if (visits == 0.0) continue;
    policy(s, row);
    game.DecodeState(s, locals);
    for (int a = 0; a < game.num_joint_actions(); ++a) {
      if (row[a] == 0.0) continue;
      const double x = visits * row[a];
      for (int i = 0; i < agents; ++i) {
        const int width = game.agent(i).num_actions() + 1;
        local[i][locals[i] * width + game.LocalAction(a, i)] += x;
      }
    }
  }
  // The end action epsilon in every absorbing state and collided copy.
  auto add_end = [&](int s, double visits) {
    if (visits == 0.0) return;
    game.DecodeState(s, locals);
    for (int i = 0; i < agents; ++i) {
      const int width = game.agent(i).num_actions() + 1;
      local[i][locals[i] * width + width - 1] += visits;
    }
  };
  for (int s : analysis.absorbing) add_end(s, occupancy.state_visits[s]);
  for (size_t s = 0; s < occupancy.swap_end_visits.size(); ++s) {
    add_end(static_cast<int>(s), occupancy.swap_end_visits[s]);
  }
  return local;
}

namespace {

// -sum_a p log p over one policy row (0 log 0 = 0; rows below DBL_MIN count
// as DBL_MIN, an error below 1e-305). Cloned for AVX2, where the log loop
// vectorizes: every CCP iteration evaluates it for every state.
__attribute__((target_clones("avx2", "default"))) double RowEntropy(const double* p, int n) {
  double h = 0.0;
  for (int a = 0; a < n; ++a) {
    h -= p[a] * internal::LogPositive(std::max(p[a], std::numeric_limits<double>::min()));
  }
  return h;
}

}  // namespace

double JointPolicyEntropy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                          const PolicyRowFn& policy, const OccupancyMeasure& occupancy) {
  std::vector<double> row(game.num_joint_actions());
  double entropy = 0.0;
  for (int s : analysis.transient) {
    const double visits = occupancy.state_visits[s];
    if (visits == 0.0) continue;
    policy(s, row);
    entropy += visits * RowEntropy(row.data(), static_cast<int>(row.size()));
  }
  return entropy;
}

double LocalPolicyEntropySum(const std::vector<std::vector<double>>& local_occupancies,
                             const MarkovGame& game) {
  double entropy = 0.0;
  for (int i = 0; i < game.num_agents(); ++i) {
    const int width = game.agent(i).num_actions() + 1;
    const std::vector<double>& x = local_occupancies[i];
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      double y = 0.0;
      for (int a = 0; a < width; ++a) y += x[s * width + a];
      if (y <= 0.0) continue;
      for (int a = 0; a < width; ++a) {
        const double v = x[s * width + a];
        // log y - log v, not log(y / v): y / v overflows for denormal v.
        if (v > 0.0) entropy += v * (std::log(y) - std::log(v));
      }
    }
  }
  return entropy;
}

PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const PolicyRowFn& policy, const OccupancyMeasure& occupancy) {
  return EvaluatePolicy(game, analysis, policy, occupancy,
                        LocalOccupancies(game, analysis, policy, occupancy));
}

PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const PolicyRowFn& policy, const OccupancyMeasure& occupancy,
                             const std::vector<std::vector<double>>& local) {
  PolicyMetrics metrics;
  for (int s : analysis.transient) metrics.expected_length += occupancy.state_visits[s];
  for (int s : analysis.absorbing) {
    metrics.expected_length += occupancy.state_visits[s];
    if (game.IsTarget(s)) metrics.reach_avoid += occupancy.state_visits[s];
  }
  for (double visits : occupancy.swap_end_visits) metrics.expected_length += visits;
  metrics.total_correlation_bound =
      LocalPolicyEntropySum(local, game) - JointPolicyEntropy(game, analysis, policy, occupancy);
  return metrics;
}

PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const Policy& policy) {
  const PolicyRowFn rows = RowsOf(policy);
  return EvaluatePolicy(game, analysis, rows, ComputeOccupancy(game, analysis, rows));
}

}  // namespace hush

namespace hush {

PolicyRowFn DenseRows(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      std::span<const double> policy) {
  const int actions = game.num_joint_actions();
  return [&analysis, policy, actions](int s, std::span<double> row) {
    const int slot = analysis.transient_slot[s];
    std::copy(policy.begin() + static_cast<long long>(slot) * actions,
              policy.begin() + static_cast<long long>(slot + 1) * actions, row.begin());
  };
}

OccupancyMeasure OccupancyFromVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const PolicyRowFn& policy, const std::vector<double>& visits) {
  OccupancyMeasure result;
  result.state_visits.assign(game.num_joint_states(), 0.0);
  if (game.swaps_collide()) result.swap_end_visits.assign(game.num_joint_states(), 0.0);
  if (!analysis.IsTransient(game.initial_state())) {
    result.state_visits[game.initial_state()] = 1.0;
    return result;
  }
  TransitionKernel kernel(game);
  std::vector<double> row(game.num_joint_actions());
  std::vector<double> next;
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    const int s = analysis.transient[j];
    result.state_visits[s] = visits[j];
    if (visits[j] == 0.0) continue;
    policy(s, row);
    kernel.Bind(s);
    next.resize(kernel.num_successors());
    kernel.PushForward(row, next);
    // A swap slot's probability ends in the collided copy of its successor.
    for (int k : kernel.swap_slots()) {
      result.swap_end_visits[kernel.successors()[k]] += visits[j] * next[k];
      next[k] = 0.0;
    }
    for (int k = 0; k < kernel.num_successors(); ++k) {
      const int target = kernel.successors()[k];
      if (analysis.IsAbsorbing(target)) result.state_visits[target] += visits[j] * next[k];
    }
  }
  return result;
}

}  // namespace hush
