#include "planning/baseline.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "planning/internal/parallel_states.h"
#include "planning/internal/transient_chain.h"
#include "planning/transition_kernel.h"

namespace hush {
namespace {

// Scratch space of ActionValues, one per thread.
struct ActionValueScratch {
  std::vector<double> next;
  std::vector<double> target;
  std::vector<double> terminal;
  explicit ActionValueScratch(int actions) : target(actions) {}
};

// q(a) = P(T | s_j, a) + sum_{s' transient} T(s_j, a, s') V(s').
void ActionValues(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                  const TransientTables& tables, const std::vector<double>& value, long long j,
                  TransitionKernel& kernel, ActionValueScratch& scratch, std::span<double> q) {
  const int actions = game.num_joint_actions();
  kernel.Bind(analysis.transient[j]);
  std::vector<double>& next = scratch.next;
  next.resize(kernel.num_successors());
  for (int k = 0; k < kernel.num_successors(); ++k) {
    const int slot = analysis.transient_slot[kernel.successors()[k]];
    next[k] = slot >= 0 ? value[slot] : 0.0;
  }
  kernel.MaskSwaps(next, 0.0);
  kernel.PullBack(next, q);
  TargetProbabilityRow(game, analysis, tables, j, kernel, scratch.terminal, scratch.target);
  for (int a = 0; a < actions; ++a) q[a] += scratch.target[a];
}

// Per transient slot, the joint actions whose value is within `tolerance` of
// the best, ascending: slot j's are actions[start[j] .. start[j + 1]).
struct ActionSets {
  std::vector<long long> start;
  std::vector<int> actions;
};

ActionSets NearOptimalActions(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                              const TransientTables& tables, const std::vector<double>& value,
                              double tolerance, int threads) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  // One bit per (slot, action) from the threads, then the sets in slot order.
  std::vector<std::uint8_t> near(static_cast<size_t>(n) * actions, 0);
  internal::ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
    TransitionKernel kernel(game);
    ActionValueScratch scratch(actions);
    std::vector<double> q(actions);
    for (long long j = begin; j < end; ++j) {
      ActionValues(game, analysis, tables, value, j, kernel, scratch, q);
      const double best = *std::max_element(q.begin(), q.end());
      for (int a = 0; a < actions; ++a) near[j * actions + a] = q[a] >= best - tolerance;
    }
  });
  ActionSets sets;
  sets.start.assign(1, 0);
  for (long long j = 0; j < n; ++j) {
    for (int a = 0; a < actions; ++a) {
      if (near[j * actions + a]) sets.actions.push_back(a);
    }
    sets.start.push_back(static_cast<long long>(sets.actions.size()));
  }
  return sets;
}

// Which actions a slot may settle with, from the most restricted: the plain
// argmax (the lowest near-optimal index), any near-optimal action, any action.
enum class Candidates { kPlain, kNearOptimal, kAny };

// The first candidate action of slot j that enters T or a settled slot with
// positive probability (progress[a]), or -1.
int FirstProgress(const ActionSets& preferred, long long j, Candidates candidates,
                  std::span<const double> progress) {
  if (candidates == Candidates::kAny) {
    const auto it =
        std::find_if(progress.begin(), progress.end(), [](double p) { return p > 0.0; });
    return it == progress.end() ? -1 : static_cast<int>(it - progress.begin());
  }
  const long long end =
      candidates == Candidates::kPlain ? preferred.start[j] + 1 : preferred.start[j + 1];
  for (long long i = preferred.start[j]; i < end; ++i) {
    if (progress[preferred.actions[i]] > 0.0) return preferred.actions[i];
  }
  return -1;
}

// One deterministic action per transient slot such that every slot has a
// path of positive probability to T: the policy ends with probability 1.
// Slots settle breadth first from T: at each sweep an unsettled slot whose
// candidate enters T or a settled slot with positive probability takes it.
// Candidates widen only when a sweep settles nothing, and narrow again after
// one that settles some, so the plain argmax is kept wherever it leads to T
// (where it is proper: every state of the paper's worlds) and replaced, by
// the lowest near-optimal action that makes progress, only where it cycles.
std::vector<int> ProperChoice(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                              const ActionSets& preferred, int threads) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  std::vector<int> chosen(n, -1);
  std::vector<int> pick(n, -1);
  Candidates candidates = Candidates::kPlain;
  for (long long unsettled = n; unsettled > 0;) {
    internal::ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
      TransitionKernel kernel(game);
      std::vector<double> settled;
      std::vector<double> progress(actions);
      for (long long j = begin; j < end; ++j) {
        pick[j] = -1;
        if (chosen[j] >= 0) continue;
        kernel.Bind(analysis.transient[j]);
        settled.resize(kernel.num_successors());
        for (int k = 0; k < kernel.num_successors(); ++k) {
          const int next = kernel.successors()[k];
          const int slot = analysis.transient_slot[next];
          settled[k] = game.IsTarget(next) || (slot >= 0 && chosen[slot] >= 0) ? 1.0 : 0.0;
        }
        kernel.MaskSwaps(settled, 0.0);
        kernel.PullBack(settled, progress);
        pick[j] = FirstProgress(preferred, j, candidates, progress);
      }
    });
    long long settled_now = 0;
    for (long long j = 0; j < n; ++j) {
      if (pick[j] >= 0) {
        chosen[j] = pick[j];
        ++settled_now;
      }
    }
    unsettled -= settled_now;
    if (settled_now > 0) {
      candidates = Candidates::kPlain;
    } else if (candidates != Candidates::kAny) {
      candidates = candidates == Candidates::kPlain ? Candidates::kNearOptimal : Candidates::kAny;
    } else {
      // Every transient state can reach T (the analysis): unreachable here.
      std::fprintf(stderr, "hush: internal error: a transient state cannot reach the target\n");
      std::abort();
    }
  }
  return chosen;
}

// The row function of one action per transient slot (`chosen`, by reference).
PolicyRowFn DeterministicRows(const ReachAvoidAnalysis& analysis, const std::vector<int>& chosen) {
  return [&analysis, &chosen](int s, std::span<double> row) {
    std::fill(row.begin(), row.end(), 0.0);
    row[chosen[analysis.transient_slot[s]]] = 1.0;
  };
}

// Policy iteration on the expected number of steps to T u D' over the
// near-optimal actions, from the proper policy `chosen`: the stochastic
// shortest path among the policies that maximize v. Each policy stays proper
// (every step costs one), so each evaluation is a regular solve. A slot
// changes its action only for one shorter by more than 1e-9 steps (the
// lowest such index on ties), so the iteration ends.
std::vector<int> ShortestAmong(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const ActionSets& preferred, std::vector<int> chosen, int threads) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  internal::TransientChainSolver chain(game, analysis);
  const PolicyRowFn rows = DeterministicRows(analysis, chosen);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  Eigen::VectorXd steps = ones;
  std::vector<int> improved(n);
  for (int round = 0; round < 1000; ++round) {
    chain.SetPolicy(rows, threads);
    if (!chain.Solve(/*transpose=*/false, ones, steps, 1e-13)) {
      std::fprintf(stderr, "hush: internal error: a proper baseline became improper\n");
      std::abort();
    }
    internal::ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
      TransitionKernel kernel(game);
      std::vector<double> next;
      std::vector<double> expected(actions);
      for (long long j = begin; j < end; ++j) {
        kernel.BindLocal(chain.Locals(j));
        const std::span<const int> slots = chain.SuccessorSlots(j);
        next.resize(slots.size());
        for (size_t k = 0; k < slots.size(); ++k) next[k] = slots[k] >= 0 ? steps[slots[k]] : 0.0;
        kernel.PullBack(next, expected);
        improved[j] = chosen[j];
        double best = expected[chosen[j]] - 1e-9;
        for (long long i = preferred.start[j]; i < preferred.start[j + 1]; ++i) {
          const int a = preferred.actions[i];
          if (expected[a] < best) {
            best = expected[a];
            improved[j] = a;
          }
        }
      }
    });
    if (improved == chosen) break;
    chosen.swap(improved);
  }
  return chosen;
}

// value <- max(value, V_pi) for a proper greedy policy pi of `value`: V_pi
// (exact, by one linear solve) is a policy's value, so at most V*, and the
// maximum of two values V with V <= TV is another, from which value
// iteration still climbs to V*. Where the chain mixes slowly (calibrated
// moves that mostly stay) this jumps ahead of thousands of sweeps.
constexpr int kJumpIterations = 500;  // BiCGSTAB iterations of a jump's solve

void JumpToPolicyValue(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       const TransientTables& tables, int threads,
                       internal::TransientChainSolver& chain, std::vector<double>& value) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  const std::vector<int> chosen = ProperChoice(
      game, analysis, NearOptimalActions(game, analysis, tables, value, 1e-12, threads), threads);
  chain.SetPolicy(DeterministicRows(analysis, chosen), threads);
  // (I - P_pi) V = P_pi(s, T).
  Eigen::VectorXd reach(n);
  Eigen::VectorXd policy_value(n);
  internal::ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
    TransitionKernel kernel(game);
    std::vector<double> scratch;
    std::vector<double> target(actions);
    for (long long j = begin; j < end; ++j) {
      if (!tables.stored) kernel.Bind(analysis.transient[j]);
      TargetProbabilityRow(game, analysis, tables, j, kernel, scratch, target);
      reach[j] = target[chosen[j]];
    }
  });
  for (long long j = 0; j < n; ++j) policy_value[j] = value[j];
  // A jump is an acceleration only: skipped when the solve is slow (a
  // policy of long expected length).
  if (!chain.TrySolve(/*transpose=*/false, reach, policy_value, 1e-14, kJumpIterations)) return;
  for (long long j = 0; j < n; ++j) value[j] = std::max(value[j], std::min(1.0, policy_value[j]));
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
  std::unique_ptr<internal::TransientChainSolver> chain;
  bool jumped = false;
  for (result.sweeps = 1; result.sweeps <= options.max_sweeps; ++result.sweeps) {
    internal::ParallelForStates(n, actions, options.threads, [&](long long begin, long long end) {
      TransitionKernel kernel(game);
      ActionValueScratch scratch(actions);
      std::vector<double> q(actions);
      for (long long j = begin; j < end; ++j) {
        ActionValues(game, analysis, tables, result.value, j, kernel, scratch, q);
        updated[j] = *std::max_element(q.begin(), q.end());
      }
    });
    double largest = 0.0;
    for (long long j = 0; j < n; ++j)
      largest = std::max(largest, std::abs(updated[j] - result.value[j]));
    result.value.swap(updated);
    if (options.on_sweep) options.on_sweep(result.sweeps, largest);
    // Done when a sweep changes nothing, or hardly anything right after a
    // jump (the policy's value is then a fixed point up to the solve).
    if (largest <= options.tolerance || (jumped && largest <= options.policy_tolerance)) break;
    jumped = result.sweeps >= options.plain_sweeps &&
             (result.sweeps - options.plain_sweeps) % options.sweeps_per_jump == 0;
    if (jumped) {
      if (!chain) chain = std::make_unique<internal::TransientChainSolver>(game, analysis);
      JumpToPolicyValue(game, analysis, tables, options.threads, *chain, result.value);
    }
  }
  result.initial_value = result.value[analysis.transient_slot[start]];
  return result;
}

Policy GreedyBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      const TransientTables& tables, const MaxReachAvoid& values,
                      double tie_tolerance, int threads) {
  const ActionSets near =
      NearOptimalActions(game, analysis, tables, values.value, tie_tolerance, threads);
  const std::vector<int> chosen =
      ShortestAmong(game, analysis, near, ProperChoice(game, analysis, near, threads), threads);
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  for (size_t j = 0; j < analysis.transient.size(); ++j)
    rows[analysis.transient[j]] = {{chosen[j], 1.0}};
  return Policy(game.num_joint_actions(), std::move(rows));
}

Policy PolicyFromDense(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       const std::vector<double>& dense) {
  return Policy::FromDense(game.num_joint_states(), game.num_joint_actions(), analysis.transient,
                           dense);
}

LpBaseline SolveLpBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const TransientTables& tables, const IpoptOptions& options) {
  LpBaseline result;
  TransientTables built;
  const TransientTables& stored = StoredTables(game, analysis, tables, built);
  result.solution = SolveWithIpopt(game, analysis, stored, stored.target_probability, 0.0,
                                   std::nullopt, nullptr, options);
  result.policy = PolicyFromDense(game, analysis, result.solution.policy);
  return result;
}

}  // namespace hush
