#include "planning/ccp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "planning/baseline.h"
#include "planning/internal/capped_search.h"
#include "planning/internal/streamed_ccp.h"

namespace hush {

const char* ToString(SubproblemSolver solver) {
  return solver == SubproblemSolver::kFast ? "fast" : "ipopt";
}

namespace {

double ExpectedLengthOf(const ProgramSolution& solution, const TransientTables& tables) {
  const int actions = tables.num_actions;
  double length = 0.0;
  for (size_t j = 0; j < solution.visits.size(); ++j) {
    for (int a = 0; a < actions; ++a) {
      length += solution.visits[j] * solution.policy[j * actions + a] *
                tables.step_length[j * actions + a];
    }
  }
  return length;
}

using internal::Usable;

// Soft solve of the program with length cost shifted by lambda.
ProgramSolution SolveShifted(SoftBellmanSolver& solver, const TransientTables& tables,
                             std::span<const double> reward, double weight, double lambda,
                             const ProgramSolution* warm, int max_steps = -1) {
  const std::vector<double>* warm_value =
      warm != nullptr && !warm->value.empty() ? &warm->value : nullptr;
  if (lambda == 0.0) return solver.Solve(reward, weight, warm_value, max_steps);
  std::vector<double> shifted(reward.begin(), reward.end());
  for (size_t k = 0; k < shifted.size(); ++k) shifted[k] -= lambda * tables.step_length[k];
  ProgramSolution solution = solver.Solve(shifted, weight, warm_value, max_steps);
  // Report the objective of the original program: add back lambda * l.
  if (Usable(solution)) solution.objective += lambda * ExpectedLengthOf(solution, tables);
  return solution;
}

}  // namespace

ProgramSolution SolveCappedProgram(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                   const TransientTables& tables, std::span<const double> reward,
                                   double weight, std::optional<double> max_length,
                                   SubproblemSolver solver, const ProgramSolution* warm,
                                   const CcpOptions& options, double* multiplier,
                                   SoftBellmanSolver* soft_solver) {
  if (multiplier) *multiplier = 0.0;
  if (solver == SubproblemSolver::kIpopt) {
    return SolveWithIpopt(game, analysis, tables, reward, weight, max_length, warm, options.ipopt);
  }
  std::unique_ptr<SoftBellmanSolver> own;
  if (soft_solver == nullptr) {
    own = std::make_unique<SoftBellmanSolver>(game, analysis, options.soft);
    soft_solver = own.get();
  }
  SoftBellmanSolver& soft = *soft_solver;
  const auto started = std::chrono::steady_clock::now();
  double lambda = 0.0;
  int solves = 1;
  ProgramSolution solution = internal::CappedSearch<ProgramSolution>(
      [&](double shift, const ProgramSolution* from, int max_steps) {
        return SolveShifted(soft, tables, reward, weight, shift, from, max_steps);
      },
      [&](const ProgramSolution& s) { return ExpectedLengthOf(s, tables); },
      [&] {
        double top = 0.0;
        for (double c : reward) top = std::max(top, c);
        return top;
      },
      weight, tables.num_actions, max_length, warm, &lambda, &solves);
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  solution.iterations = std::max(solution.iterations, solves);
  if (multiplier) *multiplier = lambda;
  return solution;
}

ProgramSolution SolveInitialGuess(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                  const TransientTables& tables, const CcpOptions& options,
                                  double* multiplier, SoftBellmanSolver* soft_solver) {
  // c = reach * P(T) - length * step_length + entropy * H(T(s, a, .)).
  const InitialGuessOptions& guess = options.initial_guess;
  std::vector<double> reward(tables.step_length.size());
  for (size_t k = 0; k < reward.size(); ++k) {
    reward[k] = guess.reach_weight * tables.target_probability[k] -
                guess.length_weight * tables.step_length[k] +
                guess.entropy_weight * tables.transition_entropy[k];
  }
  return SolveCappedProgram(game, analysis, tables, reward, guess.entropy_weight, guess.max_length,
                            options.solver, nullptr, options, multiplier, soft_solver);
}

std::vector<double> LinearizedReward(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables,
                                     const std::vector<double>& policy,
                                     const std::vector<double>& visits, const CcpOptions& options) {
  const PolicyRowFn rows = DenseRows(game, analysis, policy);
  const OccupancyMeasure occupancy = OccupancyFromVisits(game, analysis, rows, visits);
  return LinearizedReward(game, analysis, tables, LocalOccupancies(game, analysis, rows, occupancy),
                          options);
}

std::vector<double> LinearizedReward(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables,
                                     const std::vector<std::vector<double>>& local,
                                     const CcpOptions& options) {
  const int agents = game.num_agents();
  const int actions = game.num_joint_actions();
  const double beta = options.correlation_weight;

  // log pi_i(a^i | s^i), the end action last; floored so that exp stays finite.
  constexpr double kFloor = 1e-300;
  std::vector<std::vector<double>> log_local(agents);
  for (int i = 0; i < agents; ++i) {
    const int width = game.agent(i).num_actions() + 1;
    log_local[i].assign(local[i].size(), std::log(kFloor));
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      double y = 0.0;
      for (int a = 0; a < width; ++a) y += local[i][s * width + a];
      if (y <= 0.0) continue;
      for (int a = 0; a < width; ++a) {
        log_local[i][s * width + a] = std::log(std::max(kFloor, local[i][s * width + a] / y));
      }
    }
  }

  // Terminal part: beta * sum_i log pi_i(epsilon | s'^i) on absorbing s', and
  // on every s' whose collided copy a swap enters.
  std::vector<int> locals(agents);
  auto end_value = [&](int s) {
    game.DecodeState(s, locals);
    double log_prior = 0.0;
    for (int i = 0; i < agents; ++i) {
      const int width = game.agent(i).num_actions() + 1;
      log_prior += log_local[i][locals[i] * width + width - 1];
    }
    return beta * log_prior;
  };
  std::vector<double> terminal(game.num_joint_states(), 0.0);
  for (int s : analysis.absorbing) terminal[s] = end_value(s);
  std::vector<double> swap_terminal(game.swaps_collide() ? game.num_joint_states() : 0);
  for (size_t s = 0; s < swap_terminal.size(); ++s)
    swap_terminal[s] = end_value(static_cast<int>(s));
  std::vector<double> reward = PullBackTerminal(game, analysis, terminal, swap_terminal);

  // c = reach * P(T) - delta * step_length + beta * log rho_k(a | s).
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    game.DecodeState(analysis.transient[j], locals);
    for (int a = 0; a < actions; ++a) {
      double log_prior = 0.0;
      for (int i = 0; i < agents; ++i) {
        const int width = game.agent(i).num_actions() + 1;
        log_prior += log_local[i][locals[i] * width + game.LocalAction(a, i)];
      }
      const size_t k = j * actions + a;
      reward[k] += options.reach_weight * tables.target_probability[k] -
                   options.length_weight * tables.step_length[k] + beta * log_prior;
    }
  }
  return reward;
}

PolicyMetrics EvaluateDense(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                            const std::vector<double>& policy, const std::vector<double>& visits) {
  const PolicyRowFn rows = DenseRows(game, analysis, policy);
  return EvaluatePolicy(game, analysis, rows, OccupancyFromVisits(game, analysis, rows, visits));
}

namespace {

// CCP iterations from `current` (trace row 0 is `current` itself).
MinDependencyResult RunCcp(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const TransientTables& tables, const CcpOptions& options,
                           ProgramSolution current, double multiplier, SoftBellmanSolver& soft,
                           const std::string& start_name,
                           const std::function<void(const CcpIterate&)>& progress,
                           std::chrono::steady_clock::time_point started) {
  MinDependencyResult result;
  // Local occupancies of the last iterate: C-bar of the trace row and the
  // linearization point of the next subproblem.
  std::vector<std::vector<double>> local;
  auto record = [&](int iteration, const ProgramSolution& solution, double lambda) {
    CcpIterate row;
    row.iteration = iteration;
    row.status = solution.status;
    row.message = solution.message;
    row.solver_iterations = solution.iterations;
    row.seconds = solution.seconds;
    row.subproblem_objective = solution.objective;
    row.length_multiplier = lambda;
    if (Usable(solution)) {
      const PolicyRowFn rows = DenseRows(game, analysis, solution.policy);
      const OccupancyMeasure occupancy = OccupancyFromVisits(game, analysis, rows, solution.visits);
      local = LocalOccupancies(game, analysis, rows, occupancy);
      const PolicyMetrics m = EvaluatePolicy(game, analysis, rows, occupancy, local);
      row.total_correlation_bound = m.total_correlation_bound;
      row.reach_avoid = m.reach_avoid;
      row.expected_length = m.expected_length;
      row.objective = options.reach_weight * m.reach_avoid -
                      options.length_weight * m.expected_length -
                      options.correlation_weight * m.total_correlation_bound;
    }
    result.trace.push_back(row);
    if (progress) progress(row);
    return Usable(solution);
  };

  if (!record(0, current, multiplier)) {
    result.failure = start_name + ": " + ToString(current.status) + " " + current.message;
  } else {
    for (int k = 1; k <= options.iterations; ++k) {
      const std::vector<double> reward = LinearizedReward(game, analysis, tables, local, options);
      ProgramSolution next = SolveCappedProgram(
          game, analysis, tables, reward, options.correlation_weight, options.max_length,
          options.solver, &current, options, &multiplier, &soft);
      if (!record(k, next, multiplier)) {
        result.failure = "CCP iteration " + std::to_string(k) + ": " + ToString(next.status) + " " +
                         next.message;
        break;
      }
      current = std::move(next);
    }
  }
  result.ok = result.failure.empty();
  result.policy = current.policy;
  result.visits = current.visits;
  if (Usable(current)) result.metrics = EvaluateDense(game, analysis, result.policy, result.visits);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

// The initial state is absorbing: there is no policy to choose.
MinDependencyResult NothingToSynthesize(const MarkovGame& game,
                                        const ReachAvoidAnalysis& analysis) {
  MinDependencyResult result;
  result.ok = true;
  result.metrics = EvaluateDense(game, analysis, result.policy, result.visits);
  return result;
}

}  // namespace

bool UsesStreamedLayout(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                        const CcpOptions& options) {
  if (options.solver != SubproblemSolver::kFast) return false;
  return options.layout == CcpLayout::kStreamed ||
         (options.layout == CcpLayout::kAuto && IsLargeGame(game, analysis));
}

Policy MinDependencyPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const MinDependencyResult& result, int threads) {
  if (result.streamed)
    return internal::ExpandStreamedPolicy(game, analysis, *result.streamed, threads);
  return PolicyFromDense(game, analysis, result.policy);
}

MinDependencyResult SynthesizeMinDependency(
    const MarkovGame& game, const ReachAvoidAnalysis& analysis, const TransientTables& tables,
    const CcpOptions& options, const std::function<void(const CcpIterate&)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (analysis.transient.empty()) return NothingToSynthesize(game, analysis);
  if (UsesStreamedLayout(game, analysis, options)) {
    return internal::SynthesizeStreamed(
        std::make_shared<const internal::StreamedGame>(game, analysis), options, "entropy", nullptr,
        0, 0.0, progress);
  }
  TransientTables built;
  const TransientTables& stored = StoredTables(game, analysis, tables, built);
  double multiplier = 0.0;
  SoftBellmanSolver soft(game, analysis, options.soft);
  ProgramSolution start = SolveInitialGuess(game, analysis, stored, options, &multiplier, &soft);
  return RunCcp(game, analysis, stored, options, std::move(start), multiplier, soft,
                "initial guess", progress, started);
}

MinDependencyResult SynthesizeMinDependencyFrom(
    const MarkovGame& game, const ReachAvoidAnalysis& analysis, const TransientTables& tables,
    const CcpOptions& options, ProgramSolution start,
    const std::function<void(const CcpIterate&)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (analysis.transient.empty()) return NothingToSynthesize(game, analysis);
  TransientTables built;
  const TransientTables& stored = StoredTables(game, analysis, tables, built);
  SoftBellmanSolver soft(game, analysis, options.soft);
  return RunCcp(game, analysis, stored, options, std::move(start), 0.0, soft, "start", progress,
                started);
}

}  // namespace hush
