// ImaginaryPlay: the team's decision at one step of Algorithms 1 and 2 of the
// paper (imaginary play under communication loss, intermittent communication).
// It is the ONE implementation of that decision: the grid executor
// (planning/execution.h) and the physics closed loop both call Step() with the
// local states each agent observes and whether the link is up; the world
// (grid or physics) then moves the agents.
//
// With the link up, the agents share their states at the start of the step,
// agree on one joint action drawn from pi at the true joint state, and every
// agent's belief of its teammates is their shared state. With the link down,
// agent i first advances each imagined teammate j from its belief with j's part
// of the joint action agent i last acted on (the agreed one after a
// communicated step: after it each agent knows its own new state only), then
// draws a joint action from pi at its imagined joint state (own observed state
// + imagined teammates) and executes its own component. Beliefs reset to the
// true states at the next communicated step. Success is judged on the TRUE
// states by the caller; beliefs only drive each agent's own choice.
#pragma once

#include <array>
#include <span>
#include <string>

#include "base/random.h"
#include "planning/markov_game.h"
#include "planning/reach_avoid.h"
#include "planning/samplers.h"

namespace hush {

// What an agent does when its imagined joint state is absorbing (it believes
// the team done or failed) while the real episode goes on:
//  - uniform: a uniformly random joint action (the public reference code; use
//    it to reproduce the paper);
//  - stay: hold position (the last local action, `stay` on grids);
//  - resample: re-imagine the teammates' last move (up to 64 draws) until the
//    imagined state is in play or at the target; at the target it holds
//    position; if no draw is in play it acts uniformly.
enum class BelievedEnd { kUniform, kStay, kResample };
const char* ToString(BelievedEnd behaviour);

class ImaginaryPlay {
 public:
  static constexpr int kMaxAgents = 16;
  static constexpr int kResampleDraws = 64;

  // The samplers must outlive this object. Throws std::invalid_argument for
  // more than kMaxAgents agents.
  ImaginaryPlay(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                const JointPolicySampler& policy, const LocalTransitionSampler& transitions,
                BelievedEnd believed_end);

  // Starts an episode from the given local states, known to every agent.
  void Reset(std::span<const int> initial_states);

  // One decision step. observed[i] is agent i's true local state; link_up says
  // whether the agents share their states at the start of this step. Writes
  // agent i's local action to actions[i]. The agreed joint action (link up) is
  // drawn from `team`; agent i's own draws (link down) from *agents[i]. Pass
  // the same stream for all to run the team on one stream.
  void Step(std::span<const int> observed, bool link_up, RandomStream& team,
            std::span<RandomStream* const> agents, std::span<int> actions);

  int num_agents() const { return num_agents_; }
  // Agent `agent`'s current belief of `teammate`'s local state (its own
  // observed state for teammate == agent).
  int belief(int agent, int teammate) const { return belief_[agent][teammate]; }
  // The joint state agent `agent` acted on at the last step.
  int imagined_joint_state(int agent) const { return JointBelief(agent); }
  // The joint action agent `agent` acted on at the last step (agreed or imagined).
  int joint_action(int agent) const { return joint_action_[agent]; }

 private:
  void DecideAlone(int agent, int observed, RandomStream& random);
  void AdvanceTeammates(int agent, const std::array<int, kMaxAgents>& from, RandomStream& random);
  int BelievedEndAction(int imagined, RandomStream& random) const;
  int JointBelief(int agent) const;

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  const JointPolicySampler& policy_;
  const LocalTransitionSampler& transitions_;
  BelievedEnd believed_end_;
  int num_agents_;
  int stay_action_;         // every agent's last local action (stay on grids)
  bool has_acted_ = false;  // a joint action exists to advance beliefs with
  std::array<std::array<int, kMaxAgents>, kMaxAgents> belief_;    // [i][j]: i's state of j
  std::array<std::array<int, kMaxAgents>, kMaxAgents> previous_;  // before the last advance
  std::array<int, kMaxAgents> joint_action_;
};

}  // namespace hush

#include "planning/internal/imaginary_play_inl.h"
