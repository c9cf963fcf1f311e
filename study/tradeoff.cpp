#include "study/tradeoff.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <stdexcept>

#include "abstraction/grid_abstraction.h"
#include "abstraction/world_settings.h"
#include "api/policies.h"
#include "planning/execution.h"
#include "planning/synthesis.h"
#include "render/plot.h"
#include "study/output_directory.h"
#include "study/settings.h"

namespace hush {
namespace {

constexpr char kCsvHeader[] =
    "beta,start,reach_avoid_full,success_no_comm,ci95_low,ci95_high,expected_length,"
    "total_correlation_bound,objective\n";
constexpr char kDatHeader[] =
    "beta v_full success_no_comm ci_low ci_high expected_length cbar objective\n";

// One point of the curve: its CSV and pgfplots rows.
struct TradeoffRows {
  std::string csv;
  std::string dat;
};

TradeoffRows Rows(double beta, const MinDependencySynthesis& md, const SuccessEstimate& none) {
  const PolicyMetrics& m = md.result.metrics;
  const double objective = md.result.trace.empty() ? 0.0 : md.result.trace.back().objective;
  char line[512];
  TradeoffRows rows;
  std::snprintf(line, sizeof line, "%.6g,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", beta,
                md.start.c_str(), m.reach_avoid, none.rate, none.ci_low, none.ci_high,
                m.expected_length, m.total_correlation_bound, objective);
  rows.csv = line;
  std::snprintf(line, sizeof line, "%.6g %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", beta, m.reach_avoid,
                none.rate, none.ci_low, none.ci_high, m.expected_length, m.total_correlation_bound,
                objective);
  rows.dat = line;
  return rows;
}

// The curve as a figure: v_full and the no-communication success (with its
// 95% band) against beta, and C-bar against beta; both x axes logarithmic in
// spirit, beta spaced as the user listed it.
PlotFigure TradeoffFigure(const std::string& world, const PlotSeries& reach,
                          const PlotSeries& success, const PlotSeries& cbar) {
  PlotPanel top{.title = world + ": reach and success against the correlation weight",
                .x_label = "beta (correlation weight)",
                .y_label = "probability",
                .series = {reach, success},
                .probability = true,
                .legend = LegendPlace::kRight};
  PlotPanel bottom{.title = "Total correlation bound C-bar of pi_MD",
                   .x_label = "beta (correlation weight)",
                   .y_label = "C-bar (nats)",
                   .series = {cbar},
                   .legend = LegendPlace::kRight};
  return {.panels = {top, bottom}, .columns = 1, .width = 1400, .height = 900};
}

}  // namespace

void RunTradeoff(const WorldSpec& world, const TradeoffOptions& options) {
  OutputDirectory output(options.out, {.command = "tradeoff",
                                       .force = options.force,
                                       .wait = options.wait,
                                       .writes = {"tradeoff.csv", "tradeoff.dat"}});
  if (options.betas.empty()) throw std::invalid_argument("--betas needs at least one value");
  const GridAbstraction problem = BuildStudyAbstraction(world);
  const MarkovGame& game = problem.game;
  const TransientTables tables = BuildTransientTables(game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(game, problem.analysis, tables);
  const BaselineSynthesis baseline = SynthesizeBaseline(game, problem.analysis, tables, optimum,
                                                        ToBaselineMethod(world.synthesis.baseline));
  if (!baseline.ok) throw SolverError(baseline.message);
  const RolloutOptions rollouts = RolloutOptionsFromWorld(world, options.threads);

  std::string csv = kCsvHeader;
  std::string dat = "# hush tradeoff: " + world.name + " (" + std::to_string(rollouts.episodes) +
                    " episodes per point, believed end " + ToString(rollouts.believed_end) + ")\n" +
                    kDatHeader;
  PlotSeries reach{.label = "v_full (grid, exact)", .colour = 0};
  PlotSeries success{.label = "success without communication (grid)", .colour = 1};
  PlotSeries cbar{.label = "C-bar", .colour = 2};
  for (size_t k = 0; k < options.betas.size(); ++k) {
    const double beta = options.betas[k];
    MinDependencyRequest request = MinDependencyRequestFromWorld(world, options.threads);
    request.ccp.correlation_weight = beta;
    const MinDependencySynthesis md = SynthesizeMinDependencyPolicy(
        game, problem.analysis, tables, request, &baseline.policy, optimum.initial_value);
    for (const std::string& w : md.warnings) spdlog::warn("beta {:.4g}: {}", beta, w);
    if (!md.result.ok) {
      spdlog::error("beta {:.4g}: no minimum-dependency policy", beta);
      continue;
    }
    const Policy policy = MinDependencyPolicy(game, problem.analysis, md.result, options.threads);
    const SuccessEstimate none = PolicyExecutor(game, problem.analysis, policy)
                                     .Estimate(CommunicationModel::Never(), rollouts);
    const TradeoffRows rows = Rows(beta, md, none);
    csv += rows.csv;
    dat += rows.dat;
    AddPoint(reach, beta, md.result.metrics.reach_avoid);
    AddPoint(success, beta, none.rate, none.ci_low, none.ci_high);
    AddPoint(cbar, beta, md.result.metrics.total_correlation_bound);
    spdlog::info("[{}/{}] beta {:.4g}: v_full {:.4f}  no-comm success {:.4f}  C-bar {:.4f}  ({})",
                 k + 1, options.betas.size(), beta, md.result.metrics.reach_avoid, none.rate,
                 md.result.metrics.total_correlation_bound, md.start);
  }
  output.Write("tradeoff.csv", csv);
  output.Write("tradeoff.dat", dat);
  if (!reach.x.empty()) {
    WritePlotPng(output.path() / "tradeoff.png", TradeoffFigure(world.name, reach, success, cbar));
  }
  output.Commit();
  spdlog::info("wrote {}", options.out.string());
}

}  // namespace hush
