#include "planning/synthesis.h"

#include <stdexcept>

namespace hush {

const char* ToString(BaselineMethod method) {
  switch (method) {
    case BaselineMethod::kGreedy:
      return "greedy";
    case BaselineMethod::kLp:
      return "lp";
  }
  return "unknown";
}

BaselineSynthesis SynthesizeBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables, const MaxReachAvoid& optimum,
                                     BaselineMethod method) {
  BaselineSynthesis out;
  if (method == BaselineMethod::kGreedy) {
    out.ok = true;
    out.policy = GreedyBaseline(game, analysis, tables, optimum);
    return out;
  }
  IpoptOptions lp_options;
  lp_options.tolerance = 1e-13;
  LpBaseline lp = SolveLpBaseline(game, analysis, tables, lp_options);
  out.ok = lp.solution.status == SolveStatus::kConverged;
  out.lp_objective = lp.solution.objective;
  out.lp_tolerance = lp_options.tolerance;
  if (out.ok) {
    out.policy = std::move(lp.policy);
  } else {
    out.message = std::string("the baseline LP failed: ") + ToString(lp.solution.status) + " " +
                  lp.solution.message;
  }
  return out;
}

namespace {

MinDependencySynthesis FromSingleStart(MinDependencyResult result, const CcpOptions& ccp,
                                       double max_reach_avoid) {
  MinDependencySynthesis out;
  out.warnings = SynthesisWarnings(result, max_reach_avoid);
  out.result = std::move(result);
  out.start = "entropy";
  out.reach_weight = ccp.reach_weight;
  return out;
}

MinDependencySynthesis FromMultiStart(MultiStartResult run, double reach_weight) {
  MinDependencySynthesis out;
  out.warnings = run.warnings;
  if (run.best >= 0) {
    out.result = run.starts[run.best].result;
    out.start = run.starts[run.best].name;
  } else if (!run.starts.empty()) {
    out.result = run.starts.front().result;
    out.start = run.starts.front().name;
  }
  out.reach_weight = reach_weight;
  out.multistart = std::move(run);
  return out;
}

}  // namespace

MinDependencySynthesis SynthesizeMinDependencyPolicy(const MarkovGame& game,
                                                     const ReachAvoidAnalysis& analysis,
                                                     const TransientTables& tables,
                                                     const MinDependencyRequest& request,
                                                     const Policy* baseline, double max_reach_avoid,
                                                     const CcpProgress& progress) {
  if (request.min_reach && !request.multistart) {
    throw std::invalid_argument("the constrained form (min_reach) runs the multi-start CCP");
  }
  if (!request.multistart) {
    std::function<void(const CcpIterate&)> report;
    if (progress) report = [&progress](const CcpIterate& it) { progress(0, it); };
    return FromSingleStart(SynthesizeMinDependency(game, analysis, tables, request.ccp, report),
                           request.ccp, max_reach_avoid);
  }
  if (!request.min_reach) {
    return FromMultiStart(SynthesizeMultiStart(game, analysis, tables, request.ccp, request.starts,
                                               baseline, max_reach_avoid, progress),
                          request.ccp.reach_weight);
  }
  // Constrained form: the least correlated pi_MD with v_full >= v_min.
  ConstrainedOptions constraint;
  constraint.min_reach = *request.min_reach;
  ConstrainedResult search = SynthesizeWithMinReach(
      game, analysis, tables, request.ccp, request.starts, baseline, max_reach_avoid, constraint);
  MinDependencySynthesis out = FromMultiStart(std::move(search.run), search.reach_weight);
  if (!search.met) out.warnings.insert(out.warnings.begin(), search.message);
  out.constraint = std::move(search);
  return out;
}

}  // namespace hush
