#include "planning/soft_bellman.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planning/internal/fast_math.h"
#include "planning/internal/parallel_states.h"
#include "planning/internal/transient_chain.h"
#include "planning/occupancy.h"
#include "planning/transition_kernel.h"

namespace hush {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kDiverged:
      return "diverged";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

namespace {

// The soft maximum of one state from c(a) and E_a (see SoftBackup). Cloned for
// AVX2 (chosen at load time): the exp loop is the hot spot of the CCP.
__attribute__((target_clones("avx2", "default"))) void SoftmaxRow(const double* c,
                                                                  const double* expected,
                                                                  int actions, double weight,
                                                                  double* q, double& backup,
                                                                  double& gain) {
  for (int a = 0; a < actions; ++a) q[a] = c[a] + expected[a];
  // The maximum in four interleaved lanes, so that it vectorizes.
  constexpr double kLowest = -std::numeric_limits<double>::infinity();
  double lane[4] = {kLowest, kLowest, kLowest, kLowest};
  int a = 0;
  for (; a + 4 <= actions; a += 4) {
    for (int t = 0; t < 4; ++t) lane[t] = std::max(lane[t], q[a + t]);
  }
  for (; a < actions; ++a) lane[0] = std::max(lane[0], q[a]);
  const double top = std::max(std::max(lane[0], lane[1]), std::max(lane[2], lane[3]));
  const double inverse_weight = 1.0 / weight;
  for (int b = 0; b < actions; ++b) q[b] = internal::ExpNonPositive((q[b] - top) * inverse_weight);
  double sum = 0.0;
  double weighted = 0.0;
  for (int b = 0; b < actions; ++b) {
    sum += q[b];
    weighted += q[b] * expected[b];
  }
  const double inverse = 1.0 / sum;
  for (int b = 0; b < actions; ++b) q[b] *= inverse;
  backup = top + weight * std::log(sum);
  gain = backup - weighted * inverse;
}

// Q(j, a) = c(j, a) + E_a with E_a = sum_{s' transient} T(s_j, a, s') V(s'),
// then the soft maximum per state: backup[j] = w log sum_a exp(Q / w), policy =
// softmax(Q / w), and the one-step gain of that policy, sum_a pi (c - w log pi)
// = backup[j] - sum_a pi E_a (since w log pi = Q - backup): no logarithms.
// The chain is filled with the new policy on the way (every backup's policy
// is evaluated next: a Newton step or the final visits).
void SoftBackup(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                internal::TransientChainSolver& chain, std::span<const double> reward,
                double weight, const std::vector<double>& value, std::vector<double>& backup,
                std::vector<double>& policy, Eigen::VectorXd& gain, int threads) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  internal::ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
    TransitionKernel kernel(game);
    std::vector<double> next_values;
    std::vector<double> expected(actions);
    std::vector<double> pushed;
    for (long long j = begin; j < end; ++j) {
      kernel.BindLocal(chain.Locals(j));
      const std::span<const int> slots = chain.SuccessorSlots(j);
      next_values.resize(slots.size());
      for (size_t k = 0; k < slots.size(); ++k) {
        next_values[k] = slots[k] >= 0 ? value[slots[k]] : 0.0;
      }
      double* q = policy.data() + j * actions;
      kernel.PullBack(next_values, expected);
      SoftmaxRow(reward.data() + j * actions, expected.data(), actions, weight, q, backup[j],
                 gain[j]);
      chain.SetRow(j, kernel, std::span<const double>(q, actions), pushed);
    }
  });
}

// BiCGSTAB iterations a Newton evaluation of a large chain may take. The
// evaluations of the shipped worlds take at most 200; a policy that (nearly)
// never ends makes I - P (nearly) singular and BiCGSTAB stall: on the
// four-robot crossing of 17 cells a trial of the initial guess's multiplier
// search ran its 100,000 iterations and then an LU of 4 GB.
constexpr int kNewtonIterations = 500;

// Solves the Newton evaluation (I - P) V = gain from the warm start `value`:
// a small chain as Solve does (an LU when BiCGSTAB stalls), a large one
// (above kDirectSolveLimit) by at most kNewtonIterations of BiCGSTAB. False:
// no solution (the policy nearly never ends).
bool Evaluate(internal::TransientChainSolver& chain, const Eigen::VectorXd& gain,
              Eigen::VectorXd& value, double tolerance) {
  if (chain.size() <= internal::kDirectSolveLimit) {
    return chain.Solve(/*transpose=*/false, gain, value, tolerance);
  }
  return chain.TrySolve(/*transpose=*/false, gain, value, tolerance, kNewtonIterations);
}

// How a Newton step's policy evaluation came out.
enum class Evaluation {
  kBounded,    // finite values within the divergence bound
  kUnbounded,  // values above it: the program itself is unbounded
  kNeverEnds,  // singular, or values below minus the bound: costs without end
};

Evaluation Classify(bool solved, const Eigen::VectorXd& value, double divergence_value) {
  if (!solved || !value.allFinite() || value.minCoeff() < -divergence_value) {
    return Evaluation::kNeverEnds;
  }
  return value.maxCoeff() > divergence_value ? Evaluation::kUnbounded : Evaluation::kBounded;
}

// The value of the uniform policy (proper whenever T can be reached) in
// `value`: (I - P_u) V = sum_a (c - w log(1 / |A|)) / |A|. False when it is
// not finite within the divergence bound.
bool UniformValue(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                  internal::TransientChainSolver& chain, std::span<const double> reward,
                  double weight, const SoftBellmanOptions& options, Eigen::VectorXd& value) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  chain.SetPolicy(
      [actions](int, std::span<double> row) { std::fill(row.begin(), row.end(), 1.0 / actions); },
      options.threads);
  Eigen::VectorXd gain(n);
  for (long long j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int a = 0; a < actions; ++a) sum += reward[j * actions + a];
    gain[j] = sum / actions + weight * std::log(static_cast<double>(actions));
  }
  value = Eigen::VectorXd::Zero(n);
  const bool solved = chain.Solve(/*transpose=*/false, gain, value);
  return Classify(solved, value, options.divergence_value) == Evaluation::kBounded;
}

}  // namespace

SoftBellmanSolver::SoftBellmanSolver(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const SoftBellmanOptions& options)
    : game_(game),
      analysis_(analysis),
      options_(options),
      chain_(std::make_unique<internal::TransientChainSolver>(game, analysis)) {
  chain_->set_threads(options.threads);
}

SoftBellmanSolver::~SoftBellmanSolver() = default;

ProgramSolution SolveSoftBellman(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                 std::span<const double> reward, double weight,
                                 const std::vector<double>* warm_value,
                                 const SoftBellmanOptions& options) {
  SoftBellmanSolver solver(game, analysis, options);
  return solver.Solve(reward, weight, warm_value);
}

ProgramSolution SoftBellmanSolver::Solve(std::span<const double> reward, double weight,
                                         const std::vector<double>* warm_value,
                                         int max_newton_steps) {
  const MarkovGame& game = game_;
  const ReachAvoidAnalysis& analysis = analysis_;
  const SoftBellmanOptions& options = options_;
  const auto started = std::chrono::steady_clock::now();
  ProgramSolution solution;
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  if (n == 0 || weight <= 0.0) {
    solution.status = n == 0 ? SolveStatus::kConverged : SolveStatus::kSolverFailure;
    solution.message = n == 0 ? "no transient states" : "entropy weight must be positive";
    return solution;
  }
  const int start_slot = analysis.transient_slot[game.initial_state()];
  std::vector<double> value = warm_value && static_cast<long long>(warm_value->size()) == n
                                  ? *warm_value
                                  : std::vector<double>(n, 0.0);
  std::vector<double> backup(n);
  std::vector<double> policy(static_cast<size_t>(n) * actions);
  Eigen::VectorXd evaluated(n);
  Eigen::VectorXd gain(n);
  bool restarted = false;

  for (int step = 0;; ++step) {
    SoftBackup(game, analysis, *chain_, reward, weight, value, backup, policy, gain,
               options.threads);
    double residual = 0.0;
    bool finite = true;
    for (long long j = 0; j < n; ++j) {
      residual = std::max(residual, std::abs(backup[j] - value[j]));
      finite = finite && std::isfinite(backup[j]);
    }
    solution.iterations = step;
    if (!finite || std::abs(backup[start_slot]) > options.divergence_value) {
      solution.status = SolveStatus::kDiverged;
      solution.message = "soft values grow without bound";
      break;
    }
    value.swap(backup);
    if (residual <= options.residual_tolerance * std::max(1.0, std::abs(value[start_slot]))) {
      solution.status = SolveStatus::kConverged;
      break;
    }
    if (step >= (max_newton_steps >= 0 ? max_newton_steps : options.max_newton_steps)) {
      solution.status = SolveStatus::kIterationLimit;
      solution.message = "Bellman residual " + std::to_string(residual);
      break;
    }
    // Newton step: evaluate the softmax policy exactly,
    // (I - P_pi) V = sum_a pi (c - w log pi); the backup has filled P_pi.
    for (long long j = 0; j < n; ++j) evaluated[j] = value[j];
    // Inexact Newton: the evaluation only needs to be well below the current
    // Bellman residual; the stopping rule above is on the residual itself.
    const bool solved = Evaluate(*chain_, gain, evaluated, 1e-7 * residual);
    const Evaluation outcome = Classify(solved, evaluated, options.divergence_value);
    if (outcome != Evaluation::kBounded && !restarted) {
      // The softmax of values far above the optimum can (nearly) never end
      // under deterministic moves; a nearly singular evaluation is then
      // meaningless, of either sign. Newton from the value of a proper
      // policy (uniform) stays proper: every step improves on a finite value.
      // A program that is unbounded indeed diverges again.
      restarted = true;
      if (UniformValue(game, analysis, *chain_, reward, weight, options, evaluated)) {
        for (long long j = 0; j < n; ++j) value[j] = evaluated[j];
        continue;
      }
    }
    if (outcome != Evaluation::kBounded) {
      solution.status = SolveStatus::kDiverged;
      solution.message = outcome == Evaluation::kUnbounded ? "policy evaluation unbounded"
                                                           : "the softmax policy never ends";
      break;
    }
    for (long long j = 0; j < n; ++j) value[j] = evaluated[j];
  }
  if (solution.status != SolveStatus::kDiverged && chain_->NeverEndingSlot() >= 0) {
    // Probabilities below the double range (an iteration limit, far from the
    // optimum): the policy's occupancy measure is infinite.
    solution.status = SolveStatus::kDiverged;
    solution.message = "the softmax policy never ends";
  }

  solution.policy = std::move(policy);
  solution.value = value;
  const bool large = chain_->size() > internal::kDirectSolveLimit;
  if (solution.status == SolveStatus::kConverged ||
      (solution.status == SolveStatus::kIterationLimit && !large)) {
    // The chain holds the returned policy. On a large chain an iteration
    // limit's visits are not computed (no caller uses them: they cost an
    // evaluation of a policy that may nearly never end), and a converged
    // policy whose visits BiCGSTAB cannot find nearly never ends.
    solution.visits = large ? chain_->TryVisits(kNewtonIterations) : chain_->Visits();
    if (solution.visits.empty()) {
      solution.status = SolveStatus::kDiverged;
      solution.message = "the softmax policy nearly never ends";
    }
    // Primal objective of the returned policy: sum_j y_j sum_a pi (c - w log pi).
    double objective = 0.0;
    for (size_t j = 0; j < solution.visits.size(); ++j) objective += solution.visits[j] * gain[j];
    solution.objective = objective;
  }
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solution;
}

}  // namespace hush
