// The per-step code of ImaginaryPlay, inline: Monte Carlo loops call it
// millions of times per second. Included by planning/imaginary_play.h only.
#pragma once

namespace hush {

inline void ImaginaryPlay::Step(std::span<const int> observed, bool link_up, RandomStream& team,
                                std::span<RandomStream* const> agents, std::span<int> actions) {
  if (link_up) {
    // Shared states, one agreed joint action; beliefs are the true states.
    const int action = policy_.Sample(game_.EncodeState(observed), team);
    for (int i = 0; i < num_agents_; ++i) {
      for (int j = 0; j < num_agents_; ++j) belief_[i][j] = observed[j];
      joint_action_[i] = action;
    }
  } else {
    for (int i = 0; i < num_agents_; ++i) DecideAlone(i, observed[i], *agents[i]);
  }
  for (int i = 0; i < num_agents_; ++i) actions[i] = game_.LocalAction(joint_action_[i], i);
  has_acted_ = true;
}

// Algorithm 1 for one agent: advance the imagined teammates, then act on the
// imagined joint state.
inline void ImaginaryPlay::DecideAlone(int agent, int observed, RandomStream& random) {
  if (has_acted_) {
    previous_[agent] = belief_[agent];
    AdvanceTeammates(agent, previous_[agent], random);
  }
  belief_[agent][agent] = observed;
  int imagined = JointBelief(agent);
  // resample: the episode still runs, so re-imagine the teammates' last move.
  if (believed_end_ == BelievedEnd::kResample && has_acted_ &&
      analysis_.state_class[imagined] == StateClass::kDeadEnd) {
    for (int draw = 0; draw < kResampleDraws; ++draw) {
      AdvanceTeammates(agent, previous_[agent], random);
      imagined = JointBelief(agent);
      if (analysis_.state_class[imagined] != StateClass::kDeadEnd) break;
    }
  }
  joint_action_[agent] = analysis_.IsAbsorbing(imagined) ? BelievedEndAction(imagined, random)
                                                         : policy_.Sample(imagined, random);
}

// Each imagined teammate j of `agent` takes a step from from[j] with its part
// of the joint action `agent` last acted on.
inline void ImaginaryPlay::AdvanceTeammates(int agent, const std::array<int, kMaxAgents>& from,
                                            RandomStream& random) {
  const int action = joint_action_[agent];
  for (int j = 0; j < num_agents_; ++j) {
    if (j == agent) continue;
    belief_[agent][j] = transitions_.Sample(j, from[j], game_.LocalAction(action, j), random);
  }
}

inline int ImaginaryPlay::BelievedEndAction(int imagined, RandomStream& random) const {
  const bool hold = believed_end_ == BelievedEnd::kStay ||
                    (believed_end_ == BelievedEnd::kResample && game_.IsTarget(imagined));
  return hold ? stay_action_ : random.Below(game_.num_joint_actions());
}

inline int ImaginaryPlay::JointBelief(int agent) const {
  return game_.EncodeState({belief_[agent].data(), static_cast<size_t>(num_agents_)});
}

}  // namespace hush
