#include "app/common.h"

namespace hush {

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
  ccp.solver =
      world.synthesis.solver == "ipopt" ? SubproblemSolver::kIpopt : SubproblemSolver::kFast;
  ccp.soft.threads = threads;
  return ccp;
}

RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads,
                                       BelievedEnd believed_end) {
  RolloutOptions rollouts;
  rollouts.episodes = world.evaluation.episodes;
  rollouts.max_steps = world.evaluation.max_steps;
  rollouts.seed = world.evaluation.seed;
  rollouts.threads = threads;
  rollouts.believed_end = believed_end;
  return rollouts;
}

}  // namespace hush
