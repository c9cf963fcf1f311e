#include "app/tradeoff.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <stdexcept>

#include "abstraction/grid_abstraction.h"
#include "abstraction/world_settings.h"
#include "app/output_directory.h"
#include "planning/baseline.h"
#include "planning/execution.h"
#include "planning/multistart.h"

namespace hush {

int RunTradeoff(const TradeoffOptions& options) {
  OutputDirectory output(options.out, {"tradeoff", options.force});
  WorldSpec world = LoadWorld(options.world);
  if (options.episodes) world.evaluation.episodes = *options.episodes;
  if (options.iterations) world.synthesis.iterations = *options.iterations;
  if (options.starts) world.synthesis.starts = *options.starts;
  if (options.betas.empty()) throw std::invalid_argument("--betas needs at least one value");
  for (double beta : options.betas) {
    if (!(beta > 0.0)) throw std::invalid_argument("--betas values must be positive");
  }
  BelievedEnd believed_end;
  if (!ParseBelievedEnd(world.evaluation.believed_end, believed_end)) {
    throw std::invalid_argument("unknown believed_end");
  }
  const GridProblem problem = BuildGridProblem(world);
  const MarkovGame& game = problem.game;
  const TransientTables tables = BuildTransientTables(game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(game, problem.analysis, tables, optimum);

  const RolloutOptions rollouts = RolloutOptionsFromWorld(world, options.threads, believed_end);

  const char* header =
      "beta,start,reach_avoid_full,success_no_comm,ci95_low,ci95_high,expected_length,"
      "total_correlation_bound,objective";
  std::string csv = std::string(header) + "\n";
  std::string dat = "# hush tradeoff: " + world.name + " (" + std::to_string(rollouts.episodes) +
                    " episodes per point, believed end " + ToString(believed_end) + ")\n";
  dat += "beta v_full success_no_comm ci_low ci_high expected_length cbar objective\n";
  for (size_t k = 0; k < options.betas.size(); ++k) {
    const double beta = options.betas[k];
    CcpOptions ccp = CcpOptionsFromWorld(world, options.threads);
    ccp.correlation_weight = beta;
    MultiStartOptions starts;
    starts.random_starts = world.synthesis.starts;
    starts.seed = world.evaluation.seed;
    starts.threads = options.threads;
    if (options.single_start) {
      starts.reach_start = starts.baseline_start = false;
      starts.random_starts = 0;
    }
    const MultiStartResult run = SynthesizeMultiStart(game, problem.analysis, tables, ccp, starts,
                                                      &baseline, optimum.initial_value);
    if (run.best < 0) {
      spdlog::error("beta {}: every CCP start failed", beta);
      continue;
    }
    const StartOutcome& best = run.starts[run.best];
    const Policy policy = PolicyFromDense(game, problem.analysis, best.result.policy);
    const SuccessEstimate none = PolicyExecutor(game, problem.analysis, policy)
                                     .Estimate(CommunicationModel::Never(), rollouts);
    const PolicyMetrics& m = best.result.metrics;
    char line[512];
    std::snprintf(line, sizeof line, "%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", beta,
                  best.name.c_str(), m.reach_avoid, none.rate, none.ci_low, none.ci_high,
                  m.expected_length, m.total_correlation_bound, best.objective);
    csv += line;
    std::snprintf(line, sizeof line, "%.6g %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", beta,
                  m.reach_avoid, none.rate, none.ci_low, none.ci_high, m.expected_length,
                  m.total_correlation_bound, best.objective);
    dat += line;
    spdlog::info("[{}/{}] beta {:.4g}: v_full {:.4f}  no-comm success {:.4f}  C-bar {:.4f}  ({})",
                 k + 1, options.betas.size(), beta, m.reach_avoid, none.rate,
                 m.total_correlation_bound, best.name);
    for (const std::string& w : run.warnings) spdlog::warn("beta {:.4g}: {}", beta, w);
  }
  output.Write("tradeoff.csv", csv);
  output.Write("tradeoff.dat", dat);
  output.Commit();
  spdlog::info("wrote {}", options.out.string());
  return 0;
}

}  // namespace hush
