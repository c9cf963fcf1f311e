#include "app/synthesize.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "abstraction/grid_abstraction.h"
#include "abstraction/world_settings.h"
#include "app/output_directory.h"
#include "app/prism_export.h"
#include "planning/baseline.h"
#include "planning/bounds.h"
#include "planning/ccp.h"
#include "planning/constrained.h"
#include "planning/execution.h"
#include "planning/multistart.h"
#include "planning/occupancy.h"
#include "planning/policy.h"
#include "sim/world_spec.h"

namespace hush {
namespace {

using Json = nlohmann::ordered_json;

Json EstimateJson(const SuccessEstimate& e) {
  return Json{{"rate", e.rate},
              {"ci95", {e.ci_low, e.ci_high}},
              {"episodes", e.episodes},
              {"collisions", e.collisions},
              {"water", e.water},
              {"timeouts", e.timeouts},
              {"mean_steps", e.mean_steps}};
}

struct Evaluated {
  Json json;
  PolicyMetrics metrics;
  SuccessEstimate no_comm;
  SuccessEstimate full;
};

Evaluated EvaluateForReport(const GridProblem& problem, const Policy& policy,
                            const WorldSpec& world, const RolloutOptions& rollouts,
                            const std::string& label) {
  const MarkovGame& game = problem.game;
  Evaluated out;
  out.metrics = EvaluatePolicy(game, problem.analysis, policy);
  const PolicyMetrics& m = out.metrics;
  Json json;
  json["reach_avoid_full"] = m.reach_avoid;
  json["expected_length"] = m.expected_length;
  json["expected_steps"] = m.expected_length - 1.0;
  json["total_correlation_bound"] = m.total_correlation_bound;
  const double p = world.evaluation.loss_probability;
  Json bounds;
  bounds["theorem1_any_availability"] =
      ImaginaryPlayBound(m.total_correlation_bound, m.reach_avoid);
  bounds["theorem2_geometric_loss"] = {
      {"p", p},
      {"value",
       GeometricLossBound(m.total_correlation_bound, m.reach_avoid, m.expected_length, p)}};
  Json theorem3 = Json::array();
  for (double q : world.evaluation.q) {
    theorem3.push_back({{"q", q},
                        {"value", IntermittentBound(m.total_correlation_bound, m.reach_avoid,
                                                    m.expected_length, q)}});
  }
  bounds["theorem3_intermittent"] = theorem3;
  json["bounds"] = bounds;

  // Monte Carlo: Algorithm 2 over the q list, no communication, full.
  PolicyExecutor executor(game, problem.analysis, policy);
  Json grid{{"q", Json::array()},          {"rate", Json::array()},  {"ci95", Json::array()},
            {"collisions", Json::array()}, {"water", Json::array()}, {"timeouts", Json::array()}};
  for (double q : world.evaluation.q) {
    const SuccessEstimate e = executor.Estimate(CommunicationModel::Bernoulli(q), rollouts);
    grid["q"].push_back(q);
    grid["rate"].push_back(e.rate);
    grid["ci95"].push_back({e.ci_low, e.ci_high});
    grid["collisions"].push_back(e.collisions);
    grid["water"].push_back(e.water);
    grid["timeouts"].push_back(e.timeouts);
    spdlog::info("{}: q = {:.2f}: success {:.4f} [{:.4f}, {:.4f}]", label, q, e.rate, e.ci_low,
                 e.ci_high);
  }
  out.no_comm = executor.Estimate(CommunicationModel::Never(), rollouts);
  out.full = executor.Estimate(CommunicationModel::Full(), rollouts);
  const SuccessEstimate geometric =
      executor.Estimate(CommunicationModel::GeometricLoss(p), rollouts);
  json["success"] = {{"grid", grid},
                     {"no_comm", EstimateJson(out.no_comm)},
                     {"full_comm", EstimateJson(out.full)},
                     {"geometric_loss", EstimateJson(geometric)}};
  out.json = json;
  return out;
}

Json TraceJson(const std::vector<CcpIterate>& trace) {
  Json rows = Json::array();
  for (const CcpIterate& it : trace) {
    rows.push_back({{"iteration", it.iteration},
                    {"objective", it.objective},
                    {"subproblem_objective", it.subproblem_objective},
                    {"total_correlation_bound", it.total_correlation_bound},
                    {"reach_avoid_full", it.reach_avoid},
                    {"expected_length", it.expected_length},
                    {"length_multiplier", it.length_multiplier},
                    {"status", ToString(it.status)},
                    {"message", it.message},
                    {"solver_iterations", it.solver_iterations},
                    {"seconds", it.seconds}});
  }
  return rows;
}

}  // namespace

int RunSynthesize(const SynthesizeOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  OutputDirectory output(options.out, {"synthesize", options.force});
  // Everything that can be wrong with the input is checked before any output.
  WorldSpec world = LoadWorld(options.world);
  if (options.seed) world.evaluation.seed = *options.seed;
  if (options.solver) world.synthesis.solver = *options.solver;
  if (options.baseline) world.synthesis.baseline = *options.baseline;
  if (options.episodes) world.evaluation.episodes = *options.episodes;
  if (options.iterations) world.synthesis.iterations = *options.iterations;
  if (options.believed_end) world.evaluation.believed_end = *options.believed_end;
  if (options.starts) world.synthesis.starts = *options.starts;
  BelievedEnd believed_end;
  if (!ParseBelievedEnd(world.evaluation.believed_end, believed_end)) {
    throw std::invalid_argument("--believed-end must be uniform, stay or resample");
  }
  if (world.synthesis.solver != "fast" && world.synthesis.solver != "ipopt") {
    throw std::invalid_argument("--solver must be fast or ipopt");
  }
  if ((options.min_reach || options.min_reach_fraction) &&
      (options.single_start || !world.synthesis.multistart)) {
    throw std::invalid_argument("--min-reach runs the multi-start CCP; drop --single-start");
  }
  if (world.synthesis.baseline != "greedy" && world.synthesis.baseline != "lp") {
    throw std::invalid_argument("--baseline must be greedy or lp");
  }
  const GridProblem problem = BuildGridProblem(world);
  const MarkovGame& game = problem.game;
  std::optional<Policy> imported;
  if (options.baseline_file) imported = ReadPolicyCsv(*options.baseline_file, game);

  spdlog::info("world {}: {} agents, {} joint states ({} transient), {} joint actions", world.name,
               game.num_agents(), game.num_joint_states(), problem.analysis.transient.size(),
               game.num_joint_actions());
  const TransientTables tables = BuildTransientTables(game, problem.analysis);
  ValueIterationOptions vi_options;
  vi_options.threads = options.threads;
  const MaxReachAvoid optimum = SolveMaxReachAvoid(game, problem.analysis, tables, vi_options);
  spdlog::info("maximum reach-avoid probability {:.9f} ({} value-iteration sweeps)",
               optimum.initial_value, optimum.sweeps);

  // Baseline by name, or imported.
  Json baseline_info;
  Policy baseline;
  if (imported) {
    baseline = std::move(*imported);
    baseline_info = {{"kind", "file"}, {"file", options.baseline_file->string()}};
  } else if (world.synthesis.baseline == "lp") {
    IpoptOptions lp_options;
    lp_options.tolerance = 1e-13;
    LpBaseline lp = SolveLpBaseline(game, problem.analysis, tables, lp_options);
    if (lp.solution.status != SolveStatus::kConverged) {
      throw std::runtime_error(std::string("the baseline LP failed: ") +
                               ToString(lp.solution.status) + " " + lp.solution.message);
    }
    baseline = std::move(lp.policy);
    baseline_info = {{"kind", "lp"},
                     {"solver", "ipopt"},
                     {"tolerance", lp_options.tolerance},
                     {"lp_objective", lp.solution.objective},
                     {"note",
                      "interior-point solution; how it mixes near-optimal actions depends "
                      "on solver tolerances"}};
  } else {
    baseline = GreedyBaseline(game, problem.analysis, tables, optimum);
    baseline_info = {{"kind", "greedy"},
                     {"tie_break", "lowest joint action index within 1e-12 of the best value"}};
  }

  // pi_MD by the CCP.
  CcpOptions ccp = CcpOptionsFromWorld(world, options.threads);
  spdlog::info("synthesizing pi_MD: {} CCP iterations, {} solver", ccp.iterations,
               ToString(ccp.solver));
  // Multi-start by default (the CCP has local optima); --single-start runs the
  // paper's procedure alone.
  MultiStartResult multi;
  MinDependencyResult md;
  Json constraint_json;
  const bool single = options.single_start || !world.synthesis.multistart;
  if (single) {
    md = SynthesizeMinDependency(game, problem.analysis, tables, ccp, [&](const CcpIterate& it) {
      if (it.iteration % 10 == 0 || it.status != SolveStatus::kConverged) {
        spdlog::info("CCP {:3d}/{}: objective {:.6f}  C-bar {:.4f}  v_full {:.4f}  ({})",
                     it.iteration, ccp.iterations, it.objective, it.total_correlation_bound,
                     it.reach_avoid, ToString(it.status));
      }
    });
  } else {
    MultiStartOptions starts;
    starts.random_starts = world.synthesis.starts;
    starts.seed = world.evaluation.seed;
    starts.threads = options.threads;
    spdlog::info("multi-start CCP: entropy, reach, baseline and {} random starts",
                 starts.random_starts);
    if (options.min_reach || options.min_reach_fraction) {
      // Constrained form: the least correlated pi_MD with v_full >= v_min.
      ConstrainedOptions constraint;
      constraint.min_reach = options.min_reach
                                 ? *options.min_reach
                                 : *options.min_reach_fraction * optimum.initial_value;
      spdlog::info("constrained synthesis: v_full >= {:.6f}", constraint.min_reach);
      ConstrainedResult constrained =
          SynthesizeWithMinReach(game, problem.analysis, tables, ccp, starts, &baseline,
                                 optimum.initial_value, constraint);
      Json trials = Json::array();
      for (const ReachWeightTrial& t : constrained.trials) {
        trials.push_back({{"reach_weight", t.reach_weight},
                          {"reach_avoid_full", t.reach_avoid},
                          {"total_correlation_bound", t.total_correlation_bound}});
      }
      constraint_json = {{"min_reach", constraint.min_reach},
                         {"met", constrained.met},
                         {"reach_weight", constrained.reach_weight},
                         {"message", constrained.message},
                         {"trials", trials}};
      ccp.reach_weight = constrained.reach_weight;
      multi = std::move(constrained.run);
      if (!constrained.met) multi.warnings.insert(multi.warnings.begin(), constrained.message);
    } else {
      multi = SynthesizeMultiStart(game, problem.analysis, tables, ccp, starts, &baseline,
                                   optimum.initial_value);
    }
    for (const StartOutcome& s : multi.starts) {
      spdlog::info("start {:10s}: objective {:.6f}  C-bar {:.4f}  v_full {:.4f}  ({:.2f} s){}",
                   s.name, s.objective, s.result.metrics.total_correlation_bound,
                   s.result.metrics.reach_avoid, s.result.seconds,
                   &s == &multi.starts[std::max(0, multi.best)] ? "  <- best" : "");
    }
    md = multi.best >= 0 ? multi.starts[multi.best].result : multi.starts.front().result;
    for (const std::string& w : multi.warnings) spdlog::warn("{}", w);
  }
  if (!md.ok) spdlog::error("pi_MD synthesis failed: {}", md.failure);
  const Policy min_dependency = PolicyFromDense(game, problem.analysis, md.policy);

  const RolloutOptions rollouts = RolloutOptionsFromWorld(world, options.threads, believed_end);

  // Stage every file in a private directory; Commit() puts it at `out`.
  const std::filesystem::path& staging = output.path();
  {
    Evaluated base = EvaluateForReport(problem, baseline, world, rollouts, "baseline");
    base.json["policy"] = baseline_info;
    Json md_json;
    if (md.ok) {
      Evaluated evaluated = EvaluateForReport(problem, min_dependency, world, rollouts, "pi_MD");
      md_json = evaluated.json;
    }
    md_json["synthesis"] = {{"ok", md.ok},
                            {"failure", md.failure},
                            {"solver", ToString(ccp.solver)},
                            {"iterations", ccp.iterations},
                            {"reach_weight", ccp.reach_weight},
                            {"length_weight", ccp.length_weight},
                            {"correlation_weight", ccp.correlation_weight},
                            {"seconds", md.seconds}};
    md_json["ccp_trace"] = TraceJson(md.trace);
    Json start_rows = Json::array();
    for (const StartOutcome& s : multi.starts) {
      start_rows.push_back({{"start", s.name},
                            {"ok", s.result.ok},
                            {"objective", s.result.ok ? Json(s.objective) : Json(nullptr)},
                            {"reach_avoid_full", s.result.metrics.reach_avoid},
                            {"total_correlation_bound", s.result.metrics.total_correlation_bound},
                            {"expected_length", s.result.metrics.expected_length},
                            {"seconds", s.result.seconds}});
    }
    md_json["multistart"] = {
        {"enabled", !single},
        {"starts", start_rows},
        {"best", multi.best >= 0 ? Json(multi.starts[multi.best].name) : Json(nullptr)}};

    const long long transient = static_cast<long long>(problem.analysis.transient.size());
    Json report;
    report["hush_version"] = "0.1.0";
    report["world"] = {{"name", world.name},      {"file", world.source.string()},
                       {"rows", world.grid.rows}, {"cols", world.grid.cols},
                       {"slip", world.grid.slip}, {"collision", world.grid.collision}};
    report["game"] = {{"agents", game.num_agents()},
                      {"joint_states", game.num_joint_states()},
                      {"joint_actions", game.num_joint_actions()},
                      {"transient_states", transient},
                      {"absorbing_states", problem.analysis.absorbing.size()},
                      {"variables", transient * game.num_joint_actions() + transient},
                      {"constraints", 2 * transient},
                      {"full_formulation_variables",
                       static_cast<long long>(game.num_joint_states()) * game.num_joint_actions()},
                      {"max_reach_avoid", optimum.initial_value}};
    report["evaluation"] = {{"episodes", rollouts.episodes},
                            {"max_steps", rollouts.max_steps},
                            {"seed", rollouts.seed},
                            {"believed_end", ToString(believed_end)},
                            {"loss_probability", world.evaluation.loss_probability}};
    report["policies"]["baseline"] = base.json;
    if (!constraint_json.is_null()) md_json["constraint"] = constraint_json;
    report["policies"]["min_dependency"] = md_json;
    report["warnings"] = multi.warnings;
    report["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    output.Write("report.json", report.dump(2) + "\n");

    // Policies, PRISM chains, and a short summary.
    WritePolicyCsv(baseline, staging / "policy_baseline.csv");
    WritePrismChain(game, problem.analysis, baseline, staging / "chain_baseline.tra",
                    staging / "chain_baseline.lab");
    if (md.ok) {
      WritePolicyCsv(min_dependency, staging / "policy_min_dependency.csv");
      WritePrismChain(game, problem.analysis, min_dependency, staging / "chain_min_dependency.tra",
                      staging / "chain_min_dependency.lab");
    }
    std::string summary = "# hush synthesize: " + world.name + "\n\n";
    summary += "| policy | C-bar | v_full | success, no comm | success, full comm |\n";
    summary += "|---|---|---|---|---|\n";
    auto line = [](const std::string& name, const Json& j) {
      char buffer[256];
      std::snprintf(buffer, sizeof buffer, "| %s | %.3f | %.4f | %.4f | %.4f |\n", name.c_str(),
                    j["total_correlation_bound"].get<double>(), j["reach_avoid_full"].get<double>(),
                    j["success"]["no_comm"]["rate"].get<double>(),
                    j["success"]["full_comm"]["rate"].get<double>());
      return std::string(buffer);
    };
    summary += line("baseline (" + baseline_info["kind"].get<std::string>() + ")", base.json);
    if (md.ok) summary += line("min-dependency", md_json);
    if (!multi.starts.empty()) {
      summary += "\npi_MD from the best of " + std::to_string(multi.starts.size()) +
                 " CCP starts: " +
                 (multi.best >= 0 ? multi.starts[multi.best].name : std::string("none")) + ".\n";
    }
    for (const std::string& w : multi.warnings) summary += "\n**Warning:** " + w + "\n";
    summary += "\nBelieved-end behaviour: " + std::string(ToString(believed_end)) + "; " +
               std::to_string(rollouts.episodes) + " episodes per figure, seed " +
               std::to_string(rollouts.seed) + ".\n";
    output.Write("summary.md", summary);

    output.Commit();
  }
  spdlog::info("wrote {}", options.out.string());
  return md.ok ? 0 : 1;
}

}  // namespace hush
