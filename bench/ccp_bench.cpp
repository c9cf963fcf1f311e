// Prints figures: CCP synthesis of pi_MD (initial guess + N iterations) with
// the fast and the Ipopt subproblem solvers side by side, and imaginary-play
// rollouts per second with pi_base.
// Usage: ccp_bench [world.yaml] [iterations] [--no-ipopt] [--threads N]
//                  [--fast-only [repeats]] [--against-one-thread] [--trace]
//                  [--layout auto|dense|streamed]
// --threads sets the synthesis threads (default 0: all cores). --trace prints
// each CCP iteration of the fast runs as it ends (seconds, Newton steps,
// C-bar, v); --layout picks the fast solver's layout (CcpLayout, default auto).
// --fast-only runs only the fast CCP, `repeats` times (for profilers), and
// prints the median time. With --against-one-thread the repeats alternate
// between one thread and --threads, so both see the same machine load, and
// both medians are printed side by side.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "abstraction/grid_abstraction.h"
#include "planning/baseline.h"
#include "planning/ccp.h"
#include "planning/execution.h"
#include "planning/multistart.h"

using namespace hush;

namespace {

struct Arguments {
  std::string world_path = "worlds/paper_two_agent.yaml";
  int iterations = 100;
  bool with_ipopt = true;
  int fast_only_repeats = 0;  // > 0: only the fast CCP, this many times
  int threads = 0;
  bool against_one_thread = false;
  bool trace = false;
  CcpLayout layout = CcpLayout::kAuto;
};

bool ParseArguments(int argc, char** argv, Arguments& args) {
  if (argc > 1) args.world_path = argv[1];
  if (argc > 2) args.iterations = std::atoi(argv[2]);
  for (int k = 3; k < argc; ++k) {
    if (std::strcmp(argv[k], "--no-ipopt") == 0) {
      args.with_ipopt = false;
    } else if (std::strcmp(argv[k], "--threads") == 0 && k + 1 < argc) {
      args.threads = std::atoi(argv[++k]);
    } else if (std::strcmp(argv[k], "--against-one-thread") == 0) {
      args.against_one_thread = true;
    } else if (std::strcmp(argv[k], "--trace") == 0) {
      args.trace = true;
    } else if (std::strcmp(argv[k], "--layout") == 0 && k + 1 < argc) {
      const std::string layout = argv[++k];
      if (layout != "auto" && layout != "dense" && layout != "streamed") {
        std::fprintf(stderr, "ccp_bench: --layout auto|dense|streamed\n");
        return false;
      }
      args.layout = layout == "dense"      ? CcpLayout::kDense
                    : layout == "streamed" ? CcpLayout::kStreamed
                                           : CcpLayout::kAuto;
    } else if (std::strcmp(argv[k], "--fast-only") == 0) {
      args.fast_only_repeats = std::max(1, k + 1 < argc ? std::atoi(argv[++k]) : 1);
    } else {
      std::fprintf(stderr, "ccp_bench: unknown argument '%s'\n", argv[k]);
      return false;
    }
  }
  return true;
}

double SecondsSince(std::chrono::steady_clock::time_point started) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

// Prints a trace row as its iteration ends (with --trace).
std::function<void(const CcpIterate&)> Tracer(const Arguments& args) {
  if (!args.trace) return nullptr;
  return [](const CcpIterate& it) {
    if (it.trial) return;  // a solve within the initial guess
    std::printf("  iteration %3d  %7.3f s  %2d Newton steps  C-bar %.6f  v %.6f  %s\n",
                it.iteration, it.seconds, it.solver_iterations, it.total_correlation_bound,
                it.reach_avoid, ToString(it.status));
  };
}

// The fast CCP only, repeated; with against_one_thread alternating one thread
// and --threads in the same run.
void TimeFastOnly(const GridAbstraction& problem, const TransientTables& tables, CcpOptions options,
                  const Arguments& args) {
  std::vector<int> counts = {args.threads};
  if (args.against_one_thread) counts = {1, args.threads};
  std::vector<std::vector<double>> seconds(counts.size());
  double c_bar = 0.0;
  for (int r = 0; r < args.fast_only_repeats; ++r) {
    for (size_t c = 0; c < counts.size(); ++c) {
      options.soft.threads = counts[c];
      const MinDependencyResult run =
          SynthesizeMinDependency(problem.game, problem.analysis, tables, options, Tracer(args));
      seconds[c].push_back(run.seconds);
      c_bar = run.metrics.total_correlation_bound;
    }
  }
  for (size_t c = 0; c < counts.size(); ++c) {
    std::sort(seconds[c].begin(), seconds[c].end());
    std::printf(
        "fast : %d iterations + initial guess, threads %d, %d runs: median %.4f s, min %.4f "
        "s, C-bar %.4f\n",
        args.iterations, counts[c], args.fast_only_repeats, seconds[c][seconds[c].size() / 2],
        seconds[c].front(), c_bar);
  }
  if (args.against_one_thread) {
    std::printf("median threads %d / threads 1: %.3f\n", args.threads,
                seconds[1][seconds[1].size() / 2] / seconds[0][seconds[0].size() / 2]);
  }
}

// The fast CCP, then (unless --no-ipopt) the Ipopt one; returns the fast seconds.
double CompareSolvers(const GridAbstraction& problem, const TransientTables& tables,
                      CcpOptions options, const Arguments& args) {
  const MinDependencyResult fast =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options, Tracer(args));
  std::printf(
      "fast : %d iterations + initial guess  %.3f s  (initial guess %.3f s)  C-bar %.4f  v %.4f\n",
      args.iterations, fast.seconds, fast.trace[0].seconds, fast.metrics.total_correlation_bound,
      fast.metrics.reach_avoid);
  if (!args.with_ipopt) return fast.seconds;
  options.solver = SubproblemSolver::kIpopt;
  const MinDependencyResult ipopt =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  std::printf("ipopt: %d iterations + initial guess  %.3f s  C-bar %.4f  v %.4f  ok %d %s\n",
              args.iterations, ipopt.seconds, ipopt.metrics.total_correlation_bound,
              ipopt.metrics.reach_avoid, ipopt.ok, ipopt.failure.c_str());
  std::printf("ratio ipopt / fast: %.1f\n", ipopt.seconds / fast.seconds);
  return fast.seconds;
}

// Multi-start (entropy, reach, baseline, 2 random) against the single start.
void TimeMultiStart(const GridAbstraction& problem, const TransientTables& tables,
                    const CcpOptions& options, const Policy& baseline, double max_reach_avoid,
                    double single_seconds) {
  const auto started = std::chrono::steady_clock::now();
  const MultiStartResult multi = SynthesizeMultiStart(problem.game, problem.analysis, tables,
                                                      options, {}, &baseline, max_reach_avoid);
  const double seconds = SecondsSince(started);
  const bool found = multi.best >= 0;
  std::printf(
      "multi-start: %zu starts in %.3f s (%.2f x one start, 2 threads), best %s: "
      "C-bar %.4f v %.4f\n",
      multi.starts.size(), seconds, seconds / single_seconds,
      found ? multi.starts[multi.best].name.c_str() : "none",
      found ? multi.starts[multi.best].result.metrics.total_correlation_bound : 0.0,
      found ? multi.starts[multi.best].result.metrics.reach_avoid : 0.0);
}

void TimeRollouts(const GridAbstraction& problem, const Policy& baseline) {
  const PolicyExecutor executor(problem.game, problem.analysis, baseline);
  RolloutOptions rollouts;
  rollouts.episodes = 2000000;
  for (const auto& [name, comm] :
       {std::pair{"full communication", CommunicationModel::Full()},
        std::pair{"imaginary play (no comm)", CommunicationModel::Never()}}) {
    const auto started = std::chrono::steady_clock::now();
    const SuccessEstimate e = executor.Estimate(comm, rollouts);
    const double seconds = SecondsSince(started);
    std::printf("rollouts, %s: %.0f rollouts/s (%lld in %.2f s, success %.4f)\n", name,
                rollouts.episodes / seconds, rollouts.episodes, seconds, e.rate);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (!ParseArguments(argc, argv, args)) return 2;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const WorldSpec world = LoadWorld(args.world_path);
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options;
  options.reach_weight = world.synthesis.reach_weight;
  options.length_weight = world.synthesis.length_weight;
  options.correlation_weight = world.synthesis.correlation_weight;
  options.iterations = args.iterations;
  options.soft.threads = args.threads;
  options.layout = args.layout;
  std::printf("world %s: %zu transient joint states, %d joint actions\n", world.name.c_str(),
              problem.analysis.transient.size(), problem.game.num_joint_actions());
  if (args.fast_only_repeats > 0) {
    TimeFastOnly(problem, tables, options, args);
    return 0;
  }
  const double single_seconds = CompareSolvers(problem, tables, options, args);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  TimeMultiStart(problem, tables, options, baseline, optimum.initial_value, single_seconds);
  TimeRollouts(problem, baseline);
  return 0;
}
