// Prints Monte Carlo rollouts per second of the greedy baseline on a world,
// with full communication and with imaginary play (no communication), as the
// median of several repetitions. Uses only PolicyExecutor's public API, so the
// same source builds against earlier commits for side-by-side comparisons.
// Usage: rollout_bench [world.yaml] [episodes] [repetitions] [threads]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "abstraction/grid_abstraction.h"
#include "planning/baseline.h"
#include "planning/execution.h"

using namespace hush;

int main(int argc, char** argv) {
  const std::string world_path = argc > 1 ? argv[1] : "worlds/paper_two_agent.yaml";
  const long long episodes = argc > 2 ? std::atoll(argv[2]) : 1000000;
  const int repetitions = argc > 3 ? std::max(1, std::atoi(argv[3])) : 5;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 0;
  const GridAbstraction problem = BuildGridAbstraction(LoadWorld(world_path));
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  const PolicyExecutor executor(problem.game, problem.analysis, baseline);
  RolloutOptions rollouts;
  rollouts.episodes = episodes;
  rollouts.threads = threads;
  for (const auto& [name, comm] : {std::pair{"full communication", CommunicationModel::Full()},
                                   std::pair{"imaginary play", CommunicationModel::Never()}}) {
    std::vector<double> rates;
    SuccessEstimate estimate;
    for (int r = 0; r < repetitions; ++r) {
      const auto started = std::chrono::steady_clock::now();
      estimate = executor.Estimate(comm, rollouts);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      rates.push_back(static_cast<double>(episodes) / seconds);
    }
    std::sort(rates.begin(), rates.end());
    std::printf(
        "%s: median %.0f rollouts/s (min %.0f, max %.0f; %d x %lld episodes, success %.4f)\n", name,
        rates[rates.size() / 2], rates.front(), rates.back(), repetitions, episodes, estimate.rate);
  }
  return 0;
}
