#include "study/report.h"

#include "abstraction/cell_classification.h"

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
  Json json = {{"reach_avoid_full", m.reach_avoid},
               {"expected_length", m.expected_length},
               {"expected_steps", m.expected_length - 1.0},
               {"total_correlation_bound", m.total_correlation_bound},
               {"bounds", BoundsJson(figures, evaluation)},
               {"success",
                {{"grid", IntermittentJson(figures, evaluation)},
                 {"no_comm", EstimateJson(figures.no_comm)},
                 {"full_comm", EstimateJson(figures.full_comm)},
                 {"geometric_loss", EstimateJson(figures.geometric_loss)}}}};
  if (figures.reach_avoid_swaps_counted) {
    json["reach_avoid_full_swaps_counted"] = *figures.reach_avoid_swaps_counted;
  }
  return json;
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
          {"collision_rule",
           SettingNameOf(kAbstractionCollisionNames, problem.physics.abstraction.collision)},
          {"max_reach_avoid", max_reach_avoid}};
}

// Per row of the grid, one value per cell.
Json RowsJson(const std::vector<double>& values, int rows, int cols) {
  Json grid = Json::array();
  for (int r = 0; r < rows; ++r) {
    grid.push_back(std::vector<double>(values.begin() + r * cols, values.begin() + (r + 1) * cols));
  }
  return grid;
}

// The rows (cell, action) of the free cells: successors, and the trials' counts.
Json TransitionRowsJson(const GridAbstraction& problem, int agent) {
  const LocalMdp& mdp = problem.game.agent(agent);
  const SlipCalibration* calibration =
      problem.calibration.empty() ? nullptr : &problem.calibration[agent];
  Json rows = Json::array();
  for (int cell = 0; cell < mdp.num_states(); ++cell) {
    if (problem.map.terrain[cell] != Terrain::kFree) continue;
    for (int action = 0; action < mdp.num_actions(); ++action) {
      Json next = Json::array();
      for (const Successor& s : mdp.Successors(cell, action))
        next.push_back({s.state, s.probability});
      Json row = {{"cell", cell}, {"action", action}, {"next", next}};
      if (calibration) {
        Json counts = Json::array();
        for (const CellCount& c : calibration->counts[cell * mdp.num_actions() + action]) {
          counts.push_back({c.cell, c.count});
        }
        row["counts"] = counts;
        row["water_entries"] = calibration->water_entries[cell * mdp.num_actions() + action];
      }
      rows.push_back(row);
    }
  }
  return rows;
}

Json LocalTransitionsJson(const GridAbstraction& problem) {
  const std::vector<RobotSpec>& robots = problem.physics.physics.robots;
  Json json = {{"actions", {"right", "up", "left", "down", "stay"}},
               {"model", problem.calibration.empty() ? "slip" : "calibrated"}};
  if (problem.calibration.empty()) {
    json["slip"] = problem.slip;
    json["rows"] = TransitionRowsJson(problem, 0);  // every agent's: MakeGridMdp(map, slip)
    return json;
  }
  Json agents = Json::array();
  for (int i = 0; i < problem.game.num_agents(); ++i) {
    const SlipCalibration& c = problem.calibration[i];
    agents.push_back({{"robot", robots[i].name},
                      {"trials", c.trials},
                      {"epoch_s", c.epoch_duration},
                      {"rows", TransitionRowsJson(problem, i)}});
  }
  json["agents"] = agents;
  return json;
}

}  // namespace

Json AbstractionJson(const GridAbstraction& problem) {
  const CellGrid& cells = problem.cells;
  const AbstractionSpec& spec = problem.physics.abstraction;
  std::string layout = FormatLayout(problem.map, problem.agents);
  Json classes = Json::array();
  for (size_t begin = 0; begin < layout.size();) {
    const size_t end = layout.find('\n', begin);
    classes.push_back(layout.substr(begin, end - begin));
    begin = end + 1;
  }
  Json agents = Json::array();
  for (size_t i = 0; i < problem.agents.size(); ++i) {
    const GridAgent& a = problem.agents[i];
    agents.push_back({{"robot", problem.physics.physics.robots[i].name},
                      {"start", {a.start.row, a.start.col}},
                      {"goal", {a.goal.row, a.goal.col}}});
  }
  const CollisionModel& collision = problem.collision;
  return {{"rows", cells.rows},
          {"cols", cells.cols},
          {"bounds",
           {{cells.bounds.min.x, cells.bounds.min.y}, {cells.bounds.max.x, cells.bounds.max.y}}},
          {"cell_size", {cells.cell_width(), cells.cell_height()}},
          {"coverage_threshold", spec.coverage_threshold},
          {"classes", classes},
          {"coverage",
           {{"mountain", RowsJson(problem.mountain_coverage, cells.rows, cells.cols)},
            {"water", RowsJson(problem.water_coverage, cells.rows, cells.cols)}}},
          {"agents", agents},
          {"collision",
           {{"rule", SettingNameOf(kAbstractionCollisionNames, spec.collision)},
            {"radius", collision.radius},
            {"min_separation", collision.min_separation}}},
          {"local_transitions", LocalTransitionsJson(problem)}};
}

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
  json["hush_version"] = VersionText();
  const GridAbstraction& problem = *report.problem;
  json["world"] = {{"name", world.name},
                   {"file", world.source.string()},
                   {"rows", problem.cells.rows},
                   {"cols", problem.cells.cols},
                   {"slip", problem.slip},  // null when calibrated
                   {"collision", SettingNameOf(kAbstractionCollisionNames,
                                               problem.physics.abstraction.collision)}};
  json["game"] = GameJson(*report.problem, report.optimum.initial_value);
  json["evaluation"] = {{"episodes", rollouts.episodes},
                        {"max_steps", rollouts.max_steps},
                        {"seed", rollouts.seed},
                        {"believed_end", ToString(rollouts.believed_end)},
                        {"loss_probability", report.evaluation.loss_probability}};
  json["policies"]["baseline"] = FiguresJson(report.baseline, report.evaluation);
  json["policies"]["baseline"]["policy"] = BaselinePolicyJson(report.baseline_source);
  json["policies"]["min_dependency"] = MinDependencyJson(report);
  if (world.continuous) json["abstraction"] = AbstractionJson(*report.problem);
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
