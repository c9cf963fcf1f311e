#include "planning/imaginary_play.h"

#include <stdexcept>

namespace hush {

const char* ToString(BelievedEnd behaviour) {
  switch (behaviour) {
    case BelievedEnd::kUniform:
      return "uniform";
    case BelievedEnd::kStay:
      return "stay";
    case BelievedEnd::kResample:
      return "resample";
  }
  return "unknown";
}

ImaginaryPlay::ImaginaryPlay(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const JointPolicySampler& policy,
                             const LocalTransitionSampler& transitions, BelievedEnd believed_end)
    : game_(game),
      analysis_(analysis),
      policy_(policy),
      transitions_(transitions),
      believed_end_(believed_end),
      num_agents_(game.num_agents()),
      stay_action_(0) {
  if (num_agents_ > kMaxAgents) {
    throw std::invalid_argument("imaginary play supports at most " + std::to_string(kMaxAgents) +
                                " agents");
  }
  for (int j = 0; j < num_agents_; ++j) {
    stay_action_ += (game.agent(j).num_actions() - 1) * game.action_stride(j);
  }
}

void ImaginaryPlay::Reset(std::span<const int> initial_states) {
  for (int i = 0; i < num_agents_; ++i) {
    for (int j = 0; j < num_agents_; ++j) belief_[i][j] = previous_[i][j] = initial_states[j];
    joint_action_[i] = 0;
  }
  has_acted_ = false;
}

}  // namespace hush
