#include "abstraction/world_settings.h"

namespace hush {

SubproblemSolver ToSubproblemSolver(SolverSetting solver) {
  return solver == SolverSetting::kIpopt ? SubproblemSolver::kIpopt : SubproblemSolver::kFast;
}

BaselineMethod ToBaselineMethod(BaselineSetting baseline) {
  return baseline == BaselineSetting::kLp ? BaselineMethod::kLp : BaselineMethod::kGreedy;
}

BelievedEnd ToBelievedEnd(BelievedEndSetting believed_end) {
  switch (believed_end) {
    case BelievedEndSetting::kUniform:
      return BelievedEnd::kUniform;
    case BelievedEndSetting::kStay:
      return BelievedEnd::kStay;
    case BelievedEndSetting::kResample:
      return BelievedEnd::kResample;
  }
  return BelievedEnd::kResample;
}

CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads) {
  CcpOptions ccp;
  ccp.reach_weight = world.synthesis.reach_weight;
  ccp.length_weight = world.synthesis.length_weight;
  ccp.correlation_weight = world.synthesis.correlation_weight;
  ccp.iterations = world.synthesis.iterations;
  ccp.max_length = world.synthesis.max_length;
  ccp.initial_guess.length_weight = world.synthesis.initial_length_weight;
  ccp.initial_guess.entropy_weight = world.synthesis.initial_entropy_weight;
  ccp.initial_guess.max_length = world.synthesis.initial_max_length;
  ccp.solver = ToSubproblemSolver(world.synthesis.solver);
  ccp.soft.threads = threads;
  return ccp;
}

MinDependencyRequest MinDependencyRequestFromWorld(const WorldSpec& world, int threads) {
  MinDependencyRequest request;
  request.ccp = CcpOptionsFromWorld(world, threads);
  request.multistart = world.synthesis.multistart;
  request.starts.random_starts = world.synthesis.starts;
  request.starts.seed = world.synthesis.seed;
  request.starts.threads = threads;
  return request;
}

RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads) {
  RolloutOptions rollouts;
  rollouts.episodes = world.evaluation.episodes;
  rollouts.max_steps = world.evaluation.max_steps;
  rollouts.seed = world.evaluation.seed;
  rollouts.threads = threads;
  rollouts.believed_end = ToBelievedEnd(world.evaluation.believed_end);
  return rollouts;
}

EvaluationOptions EvaluationOptionsFromWorld(const WorldSpec& world, int threads) {
  EvaluationOptions evaluation;
  evaluation.q = world.evaluation.q;
  evaluation.loss_probability = world.evaluation.loss_probability;
  evaluation.rollouts = RolloutOptionsFromWorld(world, threads);
  return evaluation;
}

LinkModel WorldLink(const WorldSpec& world) {
  return world.continuous ? world.continuous->communication : LinkModel::Perfect();
}

}  // namespace hush
