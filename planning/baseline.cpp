#include "planning/baseline.h"

#include <algorithm>
#include <cmath>

#include "planning/internal/parallel.h"
#include "planning/transition_kernel.h"

namespace hush {
namespace {

// q(a) = P(T | s_j, a) + sum_{s' transient} T(s_j, a, s') V(s').
void ActionValues(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                  const TransientTables& tables, const std::vector<double>& value, long long j,
                  TransitionKernel& kernel, std::vector<double>& next, std::span<double> q) {
  const int actions = game.num_joint_actions();
  kernel.Bind(analysis.transient[j]);
  next.resize(kernel.num_successors());
  for (int k = 0; k < kernel.num_successors(); ++k) {
    const int slot = analysis.transient_slot[kernel.successors()[k]];
    next[k] = slot >= 0 ? value[slot] : 0.0;
  }
  kernel.PullBack(next, q);
  for (int a = 0; a < actions; ++a) q[a] += tables.target_probability[j * actions + a];
}

}  // namespace

MaxReachAvoid SolveMaxReachAvoid(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                 const TransientTables& tables,
                                 const ValueIterationOptions& options) {
  MaxReachAvoid result;
  const long long n = static_cast<long long>(analysis.transient.size());
  const int start = game.initial_state();
  if (n == 0) {
    result.initial_value = game.IsTarget(start) ? 1.0 : 0.0;
    return result;
  }
  const int actions = game.num_joint_actions();
  result.value.assign(n, 0.0);
  std::vector<double> updated(n);
  for (result.sweeps = 1; result.sweeps <= options.max_sweeps; ++result.sweeps) {
    internal::ParallelForStates(n, actions, options.threads, [&](long long begin, long long end) {
      TransitionKernel kernel(game);
      std::vector<double> next;
      std::vector<double> q(actions);
      for (long long j = begin; j < end; ++j) {
        ActionValues(game, analysis, tables, result.value, j, kernel, next, q);
        updated[j] = *std::max_element(q.begin(), q.end());
      }
    });
    double largest = 0.0;
    for (long long j = 0; j < n; ++j)
      largest = std::max(largest, std::abs(updated[j] - result.value[j]));
    result.value.swap(updated);
    if (largest <= options.tolerance) break;
  }
  result.initial_value = result.value[analysis.transient_slot[start]];
  return result;
}

Policy GreedyBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      const TransientTables& tables, const MaxReachAvoid& values,
                      double tie_tolerance) {
  const int actions = game.num_joint_actions();
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  TransitionKernel kernel(game);
  std::vector<double> next;
  std::vector<double> q(actions);
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    ActionValues(game, analysis, tables, values.value, static_cast<long long>(j), kernel, next, q);
    const double best = *std::max_element(q.begin(), q.end());
    const int chosen = static_cast<int>(
        std::find_if(q.begin(), q.end(), [&](double v) { return v >= best - tie_tolerance; }) -
        q.begin());
    rows[analysis.transient[j]] = {{chosen, 1.0}};
  }
  return Policy(actions, std::move(rows));
}

Policy PolicyFromDense(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       const std::vector<double>& dense) {
  const int actions = game.num_joint_actions();
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    auto& row = rows[analysis.transient[j]];
    for (int a = 0; a < actions; ++a) {
      const double p = dense[j * actions + a];
      if (p > 0.0) row.push_back({a, p});
    }
  }
  return Policy(actions, std::move(rows));
}

LpBaseline SolveLpBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const TransientTables& tables, const IpoptOptions& options) {
  LpBaseline result;
  result.solution = SolveWithIpopt(game, analysis, tables, tables.target_probability, 0.0,
                                   std::nullopt, nullptr, options);
  result.policy = PolicyFromDense(game, analysis, result.solution.policy);
  return result;
}

}  // namespace hush
