// MarkovGame: N independent local MDPs composed into a cooperative Markov game
// (paper section 3). Joint transitions are never stored: they are products of
// the local ones, T(s, a, s') = prod_i T^i(s^i, a^i, s'^i).
//
// Index conventions (public: every export and import uses them):
//  - joint state and joint action indices are mixed radix, agent 0 most
//    significant: s = ((s^0 * |S^1| + s^1) * |S^2| + s^2) ...
//  - a grid local state is row * cols + col, row 0 at the top;
//  - local grid actions are ordered right, up, left, down, stay.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hush {

// One successor of a local (state, action) pair.
struct Successor {
  int state = 0;
  double probability = 0.0;
};

// A finite local MDP with a fixed action count in every state.
class LocalMdp {
 public:
  // rows[s * num_actions + a] lists the successors of (s, a); every row must
  // sum to 1 (checked, throws std::invalid_argument otherwise).
  LocalMdp(int num_states, int num_actions, const std::vector<std::vector<Successor>>& rows);

  int num_states() const { return num_states_; }
  int num_actions() const { return num_actions_; }
  std::span<const Successor> Successors(int state, int action) const {
    const int row = state * num_actions_ + action;
    return {successors_.data() + row_start_[row], successors_.data() + row_start_[row + 1]};
  }
  // Union over actions of the successor states of `state` (sorted, unique).
  std::span<const int> Neighbours(int state) const {
    return {neighbours_.data() + neighbour_start_[state],
            neighbours_.data() + neighbour_start_[state + 1]};
  }
  // T(s, a, neighbours[k]) as a dense num_actions x |neighbours| block, row major.
  std::span<const double> NeighbourBlock(int state) const {
    return {block_.data() + block_start_[state], block_.data() + block_start_[state + 1]};
  }
  // Shannon entropy (nats) of T(s, a, .).
  double TransitionEntropy(int state, int action) const {
    return transition_entropy_[state * num_actions_ + action];
  }

 private:
  int num_states_;
  int num_actions_;
  std::vector<int> row_start_;
  std::vector<Successor> successors_;
  std::vector<int> neighbour_start_;
  std::vector<int> neighbours_;
  std::vector<int> block_start_;
  std::vector<double> block_;
  std::vector<double> transition_entropy_;
};

// Why a joint state belongs to the avoid set.
enum class AvoidCause : std::uint8_t { kNone = 0, kCollision = 1, kWater = 2 };

// Whether two agents in local states a and b exchanged them in one step: a
// went to b and b to a (the edge conflict of multi-agent path finding).
inline bool Swapped(int a_before, int b_before, int a_after, int b_after) {
  return a_before != b_before && a_after == b_before && b_after == a_before;
}

// Whether any two agents exchanged their local states from `from` to `to`.
inline bool AnySwapped(std::span<const int> from, std::span<const int> to) {
  for (size_t i = 0; i < from.size(); ++i) {
    for (size_t j = i + 1; j < from.size(); ++j) {
      if (Swapped(from[i], from[j], to[i], to[j])) return true;
    }
  }
  return false;
}

// A cooperative Markov game with a reach-avoid objective: reach a target joint
// state before any avoid joint state.
//
// With swaps_collide, a joint transition in which two agents exchange their
// local states (Swapped) is a collision too: it is a property of the
// transition (s, s'), not of a state. Such a step ends the episode in the
// collided copy of s', an absorbing state outside T that takes the end action
// like the avoid states (appendix B); every kernel that sums over successors
// (TransitionKernel::swap_slots, ForEachJointNeighbour, ForEachJointSuccessor)
// sends the step's probability there instead of to s'. The joint transition
// stays a product of the local ones, only relabelled, so the transition
// entropies still cancel in C-bar.
class MarkovGame {
 public:
  // target[s] != 0 marks target joint states, avoid[s] gives the cause of each
  // avoid joint state (kNone: not in the avoid set). Throws std::invalid_argument
  // on inconsistent sizes, or for swaps_collide when the agents' local state
  // spaces differ (an exchange compares local states across agents).
  MarkovGame(std::vector<LocalMdp> agents, std::vector<int> initial_local_states,
             std::vector<std::uint8_t> target, std::vector<AvoidCause> avoid,
             bool swaps_collide = false);

  int num_agents() const { return static_cast<int>(agents_.size()); }
  const LocalMdp& agent(int i) const { return agents_[i]; }
  int num_joint_states() const { return num_joint_states_; }
  int num_joint_actions() const { return num_joint_actions_; }
  int initial_state() const { return initial_state_; }
  const std::vector<int>& initial_local_states() const { return initial_local_states_; }

  bool IsTarget(int joint_state) const { return target_[joint_state] != 0; }
  bool IsAvoid(int joint_state) const { return avoid_[joint_state] != AvoidCause::kNone; }
  AvoidCause avoid_cause(int joint_state) const { return avoid_[joint_state]; }
  // Whether a step that exchanges two agents' local states is a collision.
  bool swaps_collide() const { return swaps_collide_; }
  // A copy of this game in which swaps collide (the paper's worlds' figures
  // with swaps counted). Throws as the constructor does.
  MarkovGame WithSwapCollisions() const;
  // Whether the step from locals `from` to locals `to` is a collision by a
  // swap under this game's rule (always false without swaps_collide).
  bool IsSwapCollision(std::span<const int> from, std::span<const int> to) const {
    return swaps_collide_ && AnySwapped(from, to);
  }

  // Mixed-radix strides: joint = sum_i local_i * stride_i.
  int state_stride(int agent) const { return state_stride_[agent]; }
  int action_stride(int agent) const { return action_stride_[agent]; }
  int LocalState(int joint_state, int agent) const {
    return (joint_state / state_stride_[agent]) % agents_[agent].num_states();
  }
  int LocalAction(int joint_action, int agent) const {
    return local_action_[static_cast<size_t>(joint_action) * agents_.size() + agent];
  }
  void DecodeState(int joint_state, std::span<int> locals) const;
  int EncodeState(std::span<const int> locals) const {
    int joint = 0;
    for (int i = 0; i < num_agents(); ++i) joint += locals[i] * state_stride_[i];
    return joint;
  }
  int EncodeAction(std::span<const int> locals) const {
    int joint = 0;
    for (int i = 0; i < num_agents(); ++i) joint += locals[i] * action_stride_[i];
    return joint;
  }

 private:
  std::vector<LocalMdp> agents_;
  std::vector<int> initial_local_states_;
  std::vector<std::uint8_t> target_;
  std::vector<AvoidCause> avoid_;
  std::vector<int> state_stride_;
  std::vector<int> action_stride_;
  std::vector<int> local_action_;  // |A| x N: local action of agent i in joint action a
  int num_joint_states_ = 1;
  int num_joint_actions_ = 1;
  int initial_state_ = 0;
  bool swaps_collide_ = false;

  void CheckSwapStates() const;
};

}  // namespace hush
