#include "api/policies.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>

#include "abstraction/world_settings.h"
#include "planning/policy.h"

namespace hush {
namespace {

void LogStarts(const MinDependencySynthesis& md) {
  for (const StartOutcome& s : md.multistart.starts) {
    spdlog::info("start {:10s}: objective {:.6f}  C-bar {:.4f}  v_full {:.4f}{}", s.name,
                 s.objective, s.result.metrics.total_correlation_bound,
                 s.result.metrics.reach_avoid,
                 md.result.ok && s.name == md.start ? "  <- returned" : "");
  }
}

}  // namespace

MaxReachAvoid SolveOptimum(const GridAbstraction& problem, const TransientTables& tables,
                           int threads) {
  const MarkovGame& game = problem.game;
  spdlog::info("{} agents, {} joint states ({} transient), {} joint actions", game.num_agents(),
               game.num_joint_states(), problem.analysis.transient.size(),
               game.num_joint_actions());
  if (problem.memory.limit > 0.0) {
    spdlog::info("the synthesis will need at most about {} of memory (the limit is {:.3g} GB)",
                 problem.memory.estimate < 1e9
                     ? fmt::format("{:.0f} MB", problem.memory.estimate / 1e6)
                     : fmt::format("{:.3g} GB", problem.memory.estimate / 1e9),
                 problem.memory.limit / 1e9);
  }
  ValueIterationOptions options;
  options.threads = threads;
  // A line every 10 s while the sweeps take long (five agents: minutes).
  const auto started = std::chrono::steady_clock::now();
  double logged = 0.0;
  options.on_sweep = [&](int sweep, double change) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (seconds < logged + 10.0) return;
    logged = seconds;
    spdlog::info(
        "maximum reach-avoid probability: sweep {}, largest change {:.1e} (to reach {:.0e}), "
        "{:.0f} s so far, {:.1f} s a sweep",
        sweep, change, options.tolerance, seconds, seconds / sweep);
  };
  MaxReachAvoid optimum = SolveMaxReachAvoid(game, problem.analysis, tables, options);
  spdlog::info("maximum reach-avoid probability {:.9f} ({} value-iteration sweeps)",
               optimum.initial_value, optimum.sweeps);
  return optimum;
}

// pi_base: imported from a CSV, or synthesized by the world's method.
BaselineSource ChooseBaseline(const WorldSpec& world,
                              const std::optional<std::filesystem::path>& file,
                              const GridAbstraction& problem, const TransientTables& tables,
                              const MaxReachAvoid& optimum) {
  BaselineSource source;
  if (file) {
    source.kind = "file";
    source.file = file->string();
    source.synthesis.ok = true;
    source.synthesis.policy = ReadPolicyCsv(*file, problem.game);
    return source;
  }
  const BaselineMethod method = ToBaselineMethod(world.synthesis.baseline);
  source.kind = ToString(method);
  source.synthesis = SynthesizeBaseline(problem.game, problem.analysis, tables, optimum, method);
  if (!source.synthesis.ok) throw SolverError(source.synthesis.message);
  return source;
}

MinDependencySynthesis SynthesizePiMd(const GridAbstraction& problem, const TransientTables& tables,
                                      const MinDependencyRequest& request, const Policy& baseline,
                                      double max_reach_avoid, const CcpWorkProgress& progress) {
  const CcpOptions& ccp = request.ccp;
  spdlog::info(
      "synthesizing pi_MD: {} CCP iterations, {} solver, {}", ccp.iterations, ToString(ccp.solver),
      !request.multistart ? "the paper's single start"
      : request.min_reach ? "least C-bar with v_full >= " + std::to_string(*request.min_reach)
                          : "multi-start");
  // Units of work: each start's row 0 (the initial guess counts
  // kInitialGuessUnits, a given start one) and its iterations.
  const std::vector<std::string> names = request.multistart ? MultiStartNames(request.starts, true)
                                                            : std::vector<std::string>{"entropy"};
  long long total = 0;
  for (const std::string& name : names) {
    total += (name == "entropy" ? kInitialGuessUnits : 1) + ccp.iterations;
  }
  std::atomic<long long> done = 0;
  // Per start: the units its initial guess's solves have counted so far
  // (each one, up to all but one of kInitialGuessUnits; row 0 adds the rest).
  std::vector<std::atomic<long long>> trials(names.size());
  MinDependencySynthesis md = SynthesizeMinDependencyPolicy(
      problem.game, problem.analysis, tables, request, &baseline, max_reach_avoid,
      [&](int start, const CcpIterate& it) {
        const size_t index = std::min<size_t>(start, names.size() - 1);
        std::atomic<long long>& counted = trials[index];
        if (it.trial) {
          if (progress && !request.min_reach && ++counted < kInitialGuessUnits) {
            progress(++done, total);
          }
          return;
        }
        if (!request.multistart &&
            (it.iteration % 10 == 0 || it.status != SolveStatus::kConverged)) {
          spdlog::info("CCP {:3d}/{}: objective {:.6f}  C-bar {:.4f}  v_full {:.4f}  ({})",
                       it.iteration, ccp.iterations, it.objective, it.total_correlation_bound,
                       it.reach_avoid, ToString(it.status));
        }
        const bool guess = it.iteration == 0 && names[index] == "entropy";
        const long long units =
            guess ? kInitialGuessUnits - std::min(counted.load(), kInitialGuessUnits - 1) : 1;
        if (progress && !request.min_reach) progress(done += units, total);
      });
  LogStarts(md);
  return md;
}

ObtainedPolicy ObtainPolicy(const WorldSpec& world, const GridAbstraction& problem,
                            const std::string& policy, int threads) {
  if (policy != "baseline" && policy != "min_dependency") {
    return {ReadPolicyCsv(policy, problem.game), {}};
  }
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveOptimum(problem, tables, threads);
  BaselineSource baseline = ChooseBaseline(world, std::nullopt, problem, tables, optimum);
  if (policy == "baseline") return {std::move(baseline.synthesis.policy), {}};
  const MinDependencyRequest request = MinDependencyRequestFromWorld(world, threads);
  const MinDependencySynthesis md =
      SynthesizePiMd(problem, tables, request, baseline.synthesis.policy, optimum.initial_value);
  if (!md.result.ok) throw SolverError("no pi_MD was found: " + md.result.failure);
  return {MinDependencyPolicy(problem.game, problem.analysis, md.result, threads), md.warnings};
}

}  // namespace hush
