#include "app/report.h"

namespace hush {
namespace {

Json BoundsJson(const PolicyFigures& figures, const EvaluationOptions& evaluation) {
  Json theorem3 = Json::array();
  for (size_t k = 0; k < evaluation.q.size(); ++k) {
    theorem3.push_back({{"q", evaluation.q[k]}, {"value", figures.intermittent_bound[k]}});
  }
  return {{"theorem1_any_availability", figures.imaginary_play_bound},
          {"theorem2_geometric_loss",
           {{"p", evaluation.loss_probability}, {"value", figures.geometric_loss_bound}}},
          {"theorem3_intermittent", theorem3}};
}

// Algorithm 2 over the q list, as columns.
Json IntermittentJson(const PolicyFigures& figures, const EvaluationOptions& evaluation) {
  Json grid{{"q", Json::array()},          {"rate", Json::array()},  {"ci95", Json::array()},
            {"collisions", Json::array()}, {"water", Json::array()}, {"timeouts", Json::array()}};
  for (size_t k = 0; k < evaluation.q.size(); ++k) {
    const SuccessEstimate& e = figures.intermittent[k];
    grid["q"].push_back(evaluation.q[k]);
    grid["rate"].push_back(e.rate);
    grid["ci95"].push_back({e.ci_low, e.ci_high});
    grid["collisions"].push_back(e.collisions);
    grid["water"].push_back(e.water);
    grid["timeouts"].push_back(e.timeouts);
  }
  return grid;
}

Json FiguresJson(const PolicyFigures& figures, const EvaluationOptions& evaluation) {
  const PolicyMetrics& m = figures.metrics;
  return {{"reach_avoid_full", m.reach_avoid},
          {"expected_length", m.expected_length},
          {"expected_steps", m.expected_length - 1.0},
          {"total_correlation_bound", m.total_correlation_bound},
          {"bounds", BoundsJson(figures, evaluation)},
          {"success",
           {{"grid", IntermittentJson(figures, evaluation)},
            {"no_comm", EstimateJson(figures.no_comm)},
            {"full_comm", EstimateJson(figures.full_comm)},
            {"geometric_loss", EstimateJson(figures.geometric_loss)}}}};
}

Json BaselinePolicyJson(const BaselineSource& source) {
  if (source.kind == "file") return {{"kind", "file"}, {"file", source.file}};
  if (source.kind == "lp") {
    return {{"kind", "lp"},
            {"solver", "ipopt"},
            {"tolerance", source.synthesis.lp_tolerance},
            {"lp_objective", source.synthesis.lp_objective},
            {"note",
             "interior-point solution; how it mixes near-optimal actions depends on solver "
             "tolerances"}};
  }
  return {{"kind", "greedy"},
          {"tie_break", "lowest joint action index within 1e-12 of the best value"}};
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
                    {"solver_iterations", it.solver_iterations}});
  }
  return rows;
}

Json StartsJson(const MultiStartResult& run) {
  Json rows = Json::array();
  for (const StartOutcome& s : run.starts) {
    rows.push_back({{"start", s.name},
                    {"ok", s.result.ok},
                    {"objective", s.result.ok ? Json(s.objective) : Json(nullptr)},
                    {"reach_avoid_full", s.result.metrics.reach_avoid},
                    {"total_correlation_bound", s.result.metrics.total_correlation_bound},
                    {"expected_length", s.result.metrics.expected_length}});
  }
  return rows;
}

Json ConstraintJson(const ConstrainedResult& constraint, double min_reach) {
  Json trials = Json::array();
  for (const ReachWeightTrial& t : constraint.trials) {
    Json starts = Json::array();
    for (const TrialStart& s : t.starts) {
      starts.push_back({{"start", s.name},
                        {"ok", s.ok},
                        {"reach_avoid_full", s.reach_avoid},
                        {"total_correlation_bound", s.total_correlation_bound}});
    }
    trials.push_back({{"reach_weight", t.reach_weight},
                      {"reach_avoid_full", t.reach_avoid},
                      {"total_correlation_bound", t.total_correlation_bound},
                      {"starts", starts}});
  }
  return {{"min_reach", min_reach},
          {"met", constraint.met},
          {"reach_weight", constraint.reach_weight},
          {"message", constraint.message},
          {"trials", trials}};
}

Json MinDependencyJson(const SynthesisReport& report) {
  const MinDependencySynthesis& md = report.min_dependency;
  const CcpOptions& ccp = report.request.ccp;
  Json json = report.min_dependency_figures
                  ? FiguresJson(*report.min_dependency_figures, report.evaluation)
                  : Json::object();
  json["synthesis"] = {{"ok", md.result.ok},
                       {"failure", md.result.failure},
                       {"solver", ToString(ccp.solver)},
                       {"iterations", ccp.iterations},
                       {"reach_weight", md.reach_weight},
                       {"length_weight", ccp.length_weight},
                       {"correlation_weight", ccp.correlation_weight},
                       {"start", md.start}};
  json["ccp_trace"] = TraceJson(md.result.trace);
  json["multistart"] = {{"enabled", report.request.multistart},
                        {"seed", report.request.starts.seed},
                        {"starts", StartsJson(md.multistart)},
                        {"best", md.result.ok ? Json(md.start) : Json(nullptr)}};
  if (md.constraint) json["constraint"] = ConstraintJson(*md.constraint, *report.request.min_reach);
  return json;
}

Json GameJson(const GridAbstraction& problem, double max_reach_avoid) {
  const MarkovGame& game = problem.game;
  const long long transient = static_cast<long long>(problem.analysis.transient.size());
  return {{"agents", game.num_agents()},
          {"joint_states", game.num_joint_states()},
          {"joint_actions", game.num_joint_actions()},
          {"transient_states", transient},
          {"absorbing_states", problem.analysis.absorbing.size()},
          {"variables", transient * game.num_joint_actions() + transient},
          {"constraints", 2 * transient},
          {"full_formulation_variables",
           static_cast<long long>(game.num_joint_states()) * game.num_joint_actions()},
          {"max_reach_avoid", max_reach_avoid}};
}

}  // namespace

Json EstimateJson(const SuccessEstimate& e) {
  return Json{{"rate", e.rate},
              {"ci95", {e.ci_low, e.ci_high}},
              {"episodes", e.episodes},
              {"collisions", e.collisions},
              {"water", e.water},
              {"timeouts", e.timeouts},
              {"mean_steps", e.mean_steps}};
}

Json ReportJson(const SynthesisReport& report) {
  const WorldSpec& world = *report.world;
  const RolloutOptions& rollouts = report.evaluation.rollouts;
  Json json;
  json["hush_version"] = HUSH_VERSION;
  json["world"] = {{"name", world.name},
                   {"file", world.source.string()},
                   {"rows", world.grid.rows},
                   {"cols", world.grid.cols},
                   {"slip", world.grid.slip},
                   {"collision", SettingNameOf(kCollisionNames, world.grid.collision)}};
  json["game"] = GameJson(*report.problem, report.optimum.initial_value);
  json["evaluation"] = {{"episodes", rollouts.episodes},
                        {"max_steps", rollouts.max_steps},
                        {"seed", rollouts.seed},
                        {"believed_end", ToString(rollouts.believed_end)},
                        {"loss_probability", report.evaluation.loss_probability}};
  json["policies"]["baseline"] = FiguresJson(report.baseline, report.evaluation);
  json["policies"]["baseline"]["policy"] = BaselinePolicyJson(report.baseline_source);
  json["policies"]["min_dependency"] = MinDependencyJson(report);
  json["warnings"] = report.warnings;
  return json;
}

Json TimingsJson(const SynthesisReport& report, double total_seconds) {
  const MinDependencySynthesis& md = report.min_dependency;
  Json starts = Json::array();
  for (const StartOutcome& s : md.multistart.starts) {
    starts.push_back({{"start", s.name}, {"seconds", s.result.seconds}});
  }
  Json iterations = Json::array();
  for (const CcpIterate& it : md.result.trace) {
    iterations.push_back({{"iteration", it.iteration}, {"seconds", it.seconds}});
  }
  return {{"seconds", total_seconds},
          {"min_dependency_seconds", md.result.seconds},
          {"starts", starts},
          {"ccp_iterations", iterations}};
}

}  // namespace hush
