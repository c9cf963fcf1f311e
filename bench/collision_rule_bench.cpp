// Prints, for each world, what a collision rule costs side by side with the
// others on the same machine in one run: the maximum reach-avoid probability
// (value iteration), the time of the analysis and value iteration, of one CCP
// (the paper's single start, N iterations, fast solver), and of imaginary-play
// rollouts of the greedy baseline. The rules alternate within each repeat so
// that all see the same machine load; medians are printed.
// Usage: collision_rule_bench [--iterations N] [--repeats R] [--episodes E]
//                             [--rules same_cell,same_cell_or_swap,...] [--no-ccp] WORLD...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "abstraction/grid_abstraction.h"
#include "planning/baseline.h"
#include "planning/ccp.h"
#include "planning/execution.h"

using namespace hush;

namespace {

struct Arguments {
  std::vector<std::string> worlds;
  std::vector<std::string> rules = {"same_cell", "same_cell_or_swap"};
  int iterations = 100;
  int repeats = 3;
  long long episodes = 200000;
  bool ccp = true;  // false (--no-ccp): value iteration and rollouts only
};

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) items.push_back(item);
  return items;
}

bool ParseArguments(int argc, char** argv, Arguments& args) {
  for (int k = 1; k < argc; ++k) {
    const bool has_value = k + 1 < argc;
    if (std::strcmp(argv[k], "--iterations") == 0 && has_value) {
      args.iterations = std::atoi(argv[++k]);
    } else if (std::strcmp(argv[k], "--repeats") == 0 && has_value) {
      args.repeats = std::max(1, std::atoi(argv[++k]));
    } else if (std::strcmp(argv[k], "--episodes") == 0 && has_value) {
      args.episodes = std::atoll(argv[++k]);
    } else if (std::strcmp(argv[k], "--no-ccp") == 0) {
      args.ccp = false;
    } else if (std::strcmp(argv[k], "--rules") == 0 && has_value) {
      args.rules = Split(argv[++k]);
    } else if (argv[k][0] == '-') {
      std::fprintf(stderr, "collision_rule_bench: unknown argument '%s'\n", argv[k]);
      return false;
    } else {
      args.worlds.push_back(argv[k]);
    }
  }
  return !args.worlds.empty();
}

double SecondsSince(std::chrono::steady_clock::time_point started) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

// The world with its collision rule replaced (grid worlds by grid.collision).
WorldSpec WithRule(WorldSpec world, const std::string& rule) {
  if (world.continuous) {
    for (const auto& entry : kAbstractionCollisionNames) {
      if (entry.name == rule) world.continuous->abstraction.collision = entry.value;
    }
  } else {
    bool known = false;
    for (const auto& entry : kCollisionNames) {
      if (entry.name == rule) world.grid.collision = entry.value, known = true;
    }
    if (!known) throw std::invalid_argument(rule + ": not a rule of grid worlds");
  }
  return world;
}

struct Timing {
  double max_reach_avoid = 0.0;
  double ccp_v = 0.0;
  double ccp_c_bar = 0.0;
  double no_comm_success = 0.0;
  std::vector<double> analysis, ccp, rollouts;  // seconds, one per repeat
};

// One CCP from the paper's start (the entropy initial guess).
void RunCcp(const WorldSpec& world, const GridAbstraction& problem, const TransientTables& tables,
            const Arguments& args, Timing& timing) {
  CcpOptions options;
  options.reach_weight = world.synthesis.reach_weight;
  options.length_weight = world.synthesis.length_weight;
  options.correlation_weight = world.synthesis.correlation_weight;
  options.iterations = args.iterations;
  const MinDependencyResult ccp =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  timing.ccp.push_back(ccp.seconds);
  timing.ccp_v = ccp.metrics.reach_avoid;
  timing.ccp_c_bar = ccp.metrics.total_correlation_bound;
}

void RunOnce(const WorldSpec& world, const Arguments& args, Timing& timing) {
  auto started = std::chrono::steady_clock::now();
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  timing.analysis.push_back(SecondsSince(started));
  timing.max_reach_avoid = optimum.initial_value;
  if (args.ccp) RunCcp(world, problem, tables, args, timing);

  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  RolloutOptions rollouts;
  rollouts.episodes = args.episodes;
  started = std::chrono::steady_clock::now();
  timing.no_comm_success = PolicyExecutor(problem.game, problem.analysis, baseline)
                               .Estimate(CommunicationModel::Never(), rollouts)
                               .rate;
  timing.rollouts.push_back(SecondsSince(started));
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void BenchWorld(const std::string& path, const Arguments& args) {
  const WorldSpec world = LoadWorld(path);
  std::vector<Timing> timings(args.rules.size());
  for (int r = 0; r < args.repeats; ++r) {
    for (size_t k = 0; k < args.rules.size(); ++k) {
      RunOnce(WithRule(world, args.rules[k]), args, timings[k]);
    }
  }
  std::printf("world %s (%d repeats, medians; CCP %d iterations; %lld rollouts)\n",
              world.name.c_str(), args.repeats, args.iterations, args.episodes);
  std::printf("  %-18s %10s %10s %10s %8s %8s %10s %8s\n", "rule", "max v", "VI s", "CCP s",
              "CCP v", "C-bar", "rollout s", "no comm");
  for (size_t k = 0; k < args.rules.size(); ++k) {
    const Timing& t = timings[k];
    char ccp[64] = "         -        -        -";
    if (args.ccp) {
      std::snprintf(ccp, sizeof ccp, "%10.3f %8.4f %8.4f", Median(t.ccp), t.ccp_v, t.ccp_c_bar);
    }
    std::printf("  %-18s %10.6f %10.3f %s %10.3f %8.4f\n", args.rules[k].c_str(), t.max_reach_avoid,
                Median(t.analysis), ccp, Median(t.rollouts), t.no_comm_success);
  }
  for (size_t k = 1; k < args.rules.size(); ++k) {
    std::printf("  %s / %s: VI %.2fx", args.rules[k].c_str(), args.rules[0].c_str(),
                Median(timings[k].analysis) / Median(timings[0].analysis));
    if (args.ccp) std::printf(", CCP %.2fx", Median(timings[k].ccp) / Median(timings[0].ccp));
    std::printf(", rollouts %.2fx\n", Median(timings[k].rollouts) / Median(timings[0].rollouts));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (!ParseArguments(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: collision_rule_bench [--iterations N] [--repeats R] "
                 "[--episodes E] [--rules a,b,...] WORLD...\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  for (const std::string& world : args.worlds) BenchWorld(world, args);
  return 0;
}
