// Prints how closely the fast (soft-Bellman) and the Ipopt subproblem solvers
// agree on one world, for worlds too large for a test (Ipopt needs minutes
// per subproblem on the three-agent worlds):
//  1. the very same subproblems (the initial guess, then those of the fast
//     CCP's first ITERATIONS iterations): both objectives and their relative
//     difference (target 1e-6);
//  2. with --traces, each solver's own CCP: the C-bar traces (target 1e-4);
//     --traces-only skips part 1.
// Usage: solver_agreement WORLD [ITERATIONS=10] [--traces | --traces-only]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "app/common.h"
#include "planning/ccp.h"

using namespace hush;

namespace {

double RelativeDifference(double a, double reference) {
  return std::abs(a - reference) / std::max(1e-12, std::abs(reference));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: solver_agreement WORLD [ITERATIONS] [--traces]\n");
    return 2;
  }
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 10;
  const bool traces_only = argc > 3 && std::strcmp(argv[3], "--traces-only") == 0;
  const bool traces = traces_only || (argc > 3 && std::strcmp(argv[3], "--traces") == 0);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const WorldSpec world = LoadWorld(argv[1]);
  const GridProblem problem = BuildGridProblem(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const CcpOptions fast_options = CcpOptionsFromWorld(world, 0);
  CcpOptions ipopt_options = fast_options;
  ipopt_options.solver = SubproblemSolver::kIpopt;
  std::printf("world %s: %zu transient joint states, %d joint actions\n", world.name.c_str(),
              problem.analysis.transient.size(), problem.game.num_joint_actions());

  // 1. The same subproblems.
  if (!traces_only) {
    std::printf("subproblem  fast objective      ipopt objective     rel. diff  ipopt s\n");
    double worst = 0.0;
    ProgramSolution current =
        SolveInitialGuess(problem.game, problem.analysis, tables, fast_options);
    for (int k = 0; k <= iterations; ++k) {
      ProgramSolution fast;
      ProgramSolution ipopt;
      if (k == 0) {
        fast = current;
        ipopt = SolveInitialGuess(problem.game, problem.analysis, tables, ipopt_options);
      } else {
        const std::vector<double> reward = LinearizedReward(
            problem.game, problem.analysis, tables, current.policy, current.visits, fast_options);
        fast = SolveCappedProgram(problem.game, problem.analysis, tables, reward,
                                  fast_options.correlation_weight, fast_options.max_length,
                                  SubproblemSolver::kFast, &current, fast_options, nullptr);
        ipopt = SolveCappedProgram(problem.game, problem.analysis, tables, reward,
                                   ipopt_options.correlation_weight, ipopt_options.max_length,
                                   SubproblemSolver::kIpopt, &current, ipopt_options, nullptr);
      }
      const double difference = RelativeDifference(fast.objective, ipopt.objective);
      worst = std::max(worst, difference);
      std::printf("%10d  %.12f  %.12f  %.2e  %7.1f  %s/%s\n", k, fast.objective, ipopt.objective,
                  difference, ipopt.seconds, ToString(fast.status), ToString(ipopt.status));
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
