// Prints how closely the fast (soft-Bellman) and the Ipopt subproblem solvers
// agree on one world, for worlds too large for a test (Ipopt needs minutes
// per subproblem on the three-agent worlds):
//  1. the very same subproblems (the initial guess, then those of the fast
//     CCP's first ITERATIONS iterations): both objectives and their relative
//     difference (target 1e-6), and the objective of Ipopt's policy evaluated
//     exactly (its visits from the chain, not from Ipopt's iterate): the
//     programs are strictly concave maximizations, so the larger of the two
//     exact values is the nearer to the optimum;
//  2. with --traces, each solver's own CCP: the C-bar traces (target 1e-4);
//     --traces-only skips part 1.
//  --from K runs Ipopt only on subproblems K and later; --ipopt-tol T sets
//  Ipopt's `tol` (default 1e-9).
// Usage: solver_agreement WORLD [ITERATIONS=10] [--traces | --traces-only]
//                         [--from K] [--ipopt-tol T]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "abstraction/grid_abstraction.h"
#include "abstraction/world_settings.h"
#include "planning/ccp.h"
#include "planning/occupancy.h"
#include "planning/soft_bellman.h"

using namespace hush;

namespace {

double RelativeDifference(double a, double reference) {
  return std::abs(a - reference) / std::max(1e-12, std::abs(reference));
}

// sum_j y_j sum_a pi (c - w log pi) of a dense policy, y from the chain.
double ExactObjective(const GridAbstraction& problem, const std::vector<double>& reward,
                      double weight, const std::vector<double>& policy) {
  const std::vector<double> visits = TransientVisits(problem.game, problem.analysis, policy);
  const int actions = problem.game.num_joint_actions();
  double objective = 0.0;
  for (size_t j = 0; j < visits.size(); ++j) {
    double gain = 0.0;
    for (int a = 0; a < actions; ++a) {
      const double p = policy[j * actions + a];
      gain += p * reward[j * actions + a] - (p > 0.0 ? weight * p * std::log(p) : 0.0);
    }
    objective += visits[j] * gain;
  }
  return objective;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: solver_agreement WORLD [ITERATIONS] [--traces | --traces-only] "
                 "[--from K] [--ipopt-tol T]\n");
    return 2;
  }
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 10;
  bool traces = false;
  bool traces_only = false;
  int from = 0;
  double ipopt_tolerance = 0.0;
  for (int k = 3; k < argc; ++k) {
    if (std::strcmp(argv[k], "--traces") == 0) {
      traces = true;
    } else if (std::strcmp(argv[k], "--traces-only") == 0) {
      traces = traces_only = true;
    } else if (std::strcmp(argv[k], "--from") == 0 && k + 1 < argc) {
      from = std::atoi(argv[++k]);
    } else if (std::strcmp(argv[k], "--ipopt-tol") == 0 && k + 1 < argc) {
      ipopt_tolerance = std::atof(argv[++k]);
    } else {
      std::fprintf(stderr, "solver_agreement: unknown argument '%s'\n", argv[k]);
      return 2;
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const WorldSpec world = LoadWorld(argv[1]);
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const CcpOptions fast_options = CcpOptionsFromWorld(world, 0);
  CcpOptions ipopt_options = fast_options;
  ipopt_options.solver = SubproblemSolver::kIpopt;
  if (ipopt_tolerance > 0.0) ipopt_options.ipopt.tolerance = ipopt_tolerance;
  std::printf("world %s: %zu transient joint states, %d joint actions\n", world.name.c_str(),
              problem.analysis.transient.size(), problem.game.num_joint_actions());

  // 1. The same subproblems.
  if (!traces_only) {
    std::printf(
        "subproblem  fast objective      ipopt objective     rel. diff  ipopt s  "
        "ipopt policy, exact  fast - exact ipopt\n");
    double worst = 0.0;
    ProgramSolution current =
        SolveInitialGuess(problem.game, problem.analysis, tables, fast_options);
    for (int k = 0; k <= iterations; ++k) {
      ProgramSolution fast;
      ProgramSolution ipopt;
      std::vector<double> reward(tables.step_length.size());
      double weight = fast_options.correlation_weight;
      if (k == 0) {
        fast = current;
        if (k >= from) {
          ipopt = SolveInitialGuess(problem.game, problem.analysis, tables, ipopt_options);
        }
        // The initial guess's program (ccp.h): v - 0.1 l + 0.1 H(X).
        const InitialGuessOptions& guess = fast_options.initial_guess;
        for (size_t i = 0; i < reward.size(); ++i) {
          reward[i] = guess.reach_weight * tables.target_probability[i] -
                      guess.length_weight * tables.step_length[i] +
                      guess.entropy_weight * tables.transition_entropy[i];
        }
        weight = guess.entropy_weight;
      } else {
        reward = LinearizedReward(problem.game, problem.analysis, tables, current.policy,
                                  current.visits, fast_options);
        fast = SolveCappedProgram(problem.game, problem.analysis, tables, reward,
                                  fast_options.correlation_weight, fast_options.max_length,
                                  SubproblemSolver::kFast, &current, fast_options, nullptr);
        if (k >= from) {
          ipopt = SolveCappedProgram(problem.game, problem.analysis, tables, reward,
                                     ipopt_options.correlation_weight, ipopt_options.max_length,
                                     SubproblemSolver::kIpopt, &current, ipopt_options, nullptr);
        }
      }
      if (k < from) {
        current = std::move(fast);
        continue;
      }
      const double difference = RelativeDifference(fast.objective, ipopt.objective);
      worst = std::max(worst, difference);
      const double exact = ExactObjective(problem, reward, weight, ipopt.policy);
      std::printf("%10d  %.12f  %.12f  %.2e  %7.1f  %.12f  %+.2e  %s/%s\n", k, fast.objective,
                  ipopt.objective, difference, ipopt.seconds, exact, fast.objective - exact,
                  ToString(fast.status), ToString(ipopt.status));
      current = std::move(fast);
    }
    std::printf("largest relative objective difference: %.2e (target 1e-6)\n", worst);
  }

  // 2. Each solver's own CCP.
  if (traces) {
    CcpOptions options = fast_options;
    options.iterations = iterations;
    const MinDependencyResult fast =
        SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
    options.solver = SubproblemSolver::kIpopt;
    const MinDependencyResult ipopt =
        SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
    double largest = 0.0;
    std::printf("iteration  fast C-bar  ipopt C-bar  abs. diff\n");
    for (size_t k = 0; k < fast.trace.size() && k < ipopt.trace.size(); ++k) {
      const double a = fast.trace[k].total_correlation_bound;
      const double b = ipopt.trace[k].total_correlation_bound;
      largest = std::max(largest, std::abs(a - b));
      std::printf("%9zu  %10.6f  %11.6f  %.2e\n", k, a, b, std::abs(a - b));
    }
    std::printf("largest C-bar difference: %.2e (target 1e-4); ipopt ok %d %s\n", largest, ipopt.ok,
                ipopt.failure.c_str());
  }
  return 0;
}
