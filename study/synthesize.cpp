#include "study/synthesize.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "abstraction/grid_abstraction.h"
#include "abstraction/world_settings.h"
#include "api/policies.h"
#include "planning/policy.h"
#include "study/output_directory.h"
#include "study/prism_export.h"
#include "study/report.h"
#include "study/settings.h"
#include "study/summary.h"

namespace hush {
namespace {

// The pi_MD request: the world's, with the constraint of the flags.
MinDependencyRequest RequestFor(const WorldSpec& world, const SynthesizeOptions& options,
                                double max_reach_avoid) {
  MinDependencyRequest request = MinDependencyRequestFromWorld(world, options.threads);
  if (options.min_reach) request.min_reach = *options.min_reach;
  if (options.min_reach_fraction) {
    request.min_reach = *options.min_reach_fraction * max_reach_avoid;
  }
  return request;
}

PolicyFigures Evaluate(const GridAbstraction& problem, const Policy& policy,
                       const EvaluationOptions& evaluation, const std::string& label) {
  return ComputePolicyFigures(problem.game, problem.analysis, policy, evaluation,
                              [&](double q, const SuccessEstimate& e) {
                                spdlog::info("{}: q = {:.2f}: success {:.4f} [{:.4f}, {:.4f}]",
                                             label, q, e.rate, e.ci_low, e.ci_high);
                              });
}

}  // namespace

void WritePolicyFiles(const OutputDirectory& output, const SynthesisReport& report,
                      const Policy& min_dependency) {
  const MarkovGame& game = report.problem->game;
  const ReachAvoidAnalysis& analysis = report.problem->analysis;
  const Policy& baseline = report.baseline_source.synthesis.policy;
  WritePolicyCsv(baseline, game, output.path() / "policy_baseline.csv");
  WritePrismChain(game, analysis, baseline, output.path() / "chain_baseline.tra",
                  output.path() / "chain_baseline.lab");
  if (report.min_dependency.result.ok) {
    WritePolicyCsv(min_dependency, game, output.path() / "policy_min_dependency.csv");
    WritePrismChain(game, analysis, min_dependency, output.path() / "chain_min_dependency.tra",
                    output.path() / "chain_min_dependency.lab");
  }
}

void CheckSynthesisOptions(const WorldSpec& world, const SynthesizeOptions& options) {
  if ((options.min_reach || options.min_reach_fraction) && !world.synthesis.multistart) {
    throw std::invalid_argument("--min-reach runs the multi-start CCP; drop --single-start");
  }
}

SynthesisReport SynthesizeAndEvaluate(const WorldSpec& world, const GridAbstraction& problem,
                                      const SynthesizeOptions& options, Policy& min_dependency) {
  SynthesisReport report;
  report.world = &world;
  report.problem = &problem;
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  report.optimum = SolveOptimum(problem, tables, options.threads);
  report.baseline_source =
      ChooseBaseline(world, options.baseline_file, problem, tables, report.optimum);
  const Policy& baseline = report.baseline_source.synthesis.policy;
  report.request = RequestFor(world, options, report.optimum.initial_value);
  CcpWorkProgress ccp_progress;
  if (options.progress) {
    ccp_progress = [&](long long done, long long total) {
      options.progress("pi_MD CCP", done, total);
    };
  }
  report.min_dependency = SynthesizePiMd(problem, tables, report.request, baseline,
                                         report.optimum.initial_value, ccp_progress);
  report.warnings = report.min_dependency.warnings;
  for (const std::string& warning : report.warnings) spdlog::warn("{}", warning);

  // Both policies' figures.
  report.evaluation = EvaluationOptionsFromWorld(world, options.threads);
  report.baseline = Evaluate(problem, baseline, report.evaluation, "baseline");
  if (report.min_dependency.result.ok) {
    min_dependency = MinDependencyPolicy(problem.game, problem.analysis,
                                         report.min_dependency.result, options.threads);
    report.min_dependency_figures = Evaluate(problem, min_dependency, report.evaluation, "pi_MD");
  } else {
    spdlog::error("pi_MD synthesis failed: {}", report.min_dependency.result.failure);
  }
  return report;
}

Status RunSynthesize(const WorldSpec& world, const SynthesizeOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  // Everything that can be wrong with the input is checked before any work.
  OutputDirectory output(options.out, {.command = "synthesize",
                                       .force = options.force,
                                       .wait = options.wait,
                                       .writes = {"report.json", "timings.json", "summary.md"}});
  CheckSynthesisOptions(world, options);
  const GridAbstraction problem = BuildStudyAbstraction(world);
  spdlog::info("world {}", world.name);
  Policy min_dependency;
  const SynthesisReport report = SynthesizeAndEvaluate(world, problem, options, min_dependency);

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  output.Write("report.json", ReportJson(report).dump(2) + "\n");
  output.Write("timings.json", TimingsJson(report, seconds).dump(2) + "\n");
  output.Write("summary.md", SummaryMarkdown(report));
  WritePolicyFiles(output, report, min_dependency);
  output.Commit();
  spdlog::info("wrote {}", options.out.string());
  return report.min_dependency.result.ok ? Status::kDone : Status::kFailed;
}

}  // namespace hush
