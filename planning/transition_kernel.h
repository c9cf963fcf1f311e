// TransitionKernel: the joint transition T(s, a, .) of one joint state, applied
// agent by agent (contracting one local transition at a time) so that nothing
// of size |A| x |S'| is ever formed. One instance per thread. Over action
// classes (ActionClasses) it applies T(s, c, .) of the joint classes instead
// of the joint actions: the same values for every member of a class.
#pragma once

#include <span>
#include <vector>

#include "planning/markov_game.h"

namespace hush {

class ActionClasses;

class TransitionKernel {
 public:
  // Over joint actions, or over the joint classes of `classes` (which must
  // outlive the kernel).
  explicit TransitionKernel(const MarkovGame& game, const ActionClasses* classes = nullptr);

  // Prepares the kernel for `joint_state`; successors are the product of the
  // agents' neighbour sets, in mixed-radix order of the neighbour slots.
  // Without with_successors only the contractions are ready (successors()
  // is then stale), which is all a caller with cached successors needs.
  void Bind(int joint_state, bool with_successors = true);
  // Bind(joint_state, false) from the already decoded local states.
  void BindLocal(std::span<const int> locals);
  int num_successors() const { return total_; }
  // Joint actions (joint classes over ActionClasses) of the bound state, and
  // agent i's local count: the action axes of PushForward and PullBack.
  int num_actions() const { return num_actions_; }
  int local_actions(int agent) const { return action_count_[agent]; }
  std::span<const int> successors() const { return successors_; }
  // The successor slots k (ascending) whose step from the bound state is a
  // collision by a swap (MarkovGame::swaps_collide; empty otherwise): their
  // probability goes to the collided copy of successors()[k], which is
  // absorbing, not to successors()[k] itself. Ready after every Bind.
  std::span<const int> swap_slots() const { return swap_slots_; }
  // values[k] = value for every swap slot k: what a successor value table
  // filled from successors() must hold there (e.g. 0 for the probability of
  // reaching T, or for the value of an absorbing state).
  void MaskSwaps(std::span<double> values, double value) const {
    for (int k : swap_slots_) values[k] = value;
  }

  // out[k] = sum_a weights[a] * T(s, a, successor k)   (weights has num_actions() entries)
  void PushForward(std::span<const double> action_weights, std::span<double> out);
  // out[a] = sum_k T(s, a, successor k) * values[k]    (out has num_actions() entries)
  void PullBack(std::span<const double> successor_values, std::span<double> out);

 private:
  void BindDecoded(bool with_successors);
  void FindSwapSlots();
  // Appends the slots in which agent i takes neighbour digit_i (j's cell)
  // and agent j digit_j (i's cell), every other agent any of its digits.
  void AddPairSwapSlots(int i, int digit_i, int j, int digit_j);
  template <bool kForward>
  void Contract(const double* input, double* output);

  const MarkovGame& game_;
  const ActionClasses* classes_;
  std::vector<int> locals_;
  std::vector<int> action_count_;  // per agent: local actions (classes) of the bound state
  int num_actions_ = 0;
  std::vector<int> neighbour_count_;
  std::vector<std::span<const double>> blocks_;  // per agent, A_i x L_i row major
  std::vector<int> successors_;
  std::vector<double> buffer_a_;
  std::vector<double> buffer_b_;
  std::vector<int> dims_;
  int total_ = 0;
  std::vector<int> swap_slots_;
  std::vector<int> slot_stride_;  // per agent: successor-slot stride of its neighbour digit
};

}  // namespace hush

namespace hush {

// Calls visit(next_joint_state, probability) for every joint successor of
// (locals, joint_action) with positive probability (product of local rows),
// but for the steps that are collisions by a swap (their probability ends in
// a collided copy: see MarkovGame).
template <typename Visit>
void ForEachJointSuccessor(const MarkovGame& game, std::span<const int> locals, int joint_action,
                           Visit&& visit) {
  const int n = game.num_agents();
  int digit[16] = {0};
  int to[16];
  std::span<const Successor> rows[16];
  for (int i = 0; i < n; ++i) {
    rows[i] = game.agent(i).Successors(locals[i], game.LocalAction(joint_action, i));
  }
  while (true) {
    int next = 0;
    double p = 1.0;
    for (int i = 0; i < n; ++i) {
      to[i] = rows[i][digit[i]].state;
      next += to[i] * game.state_stride(i);
      p *= rows[i][digit[i]].probability;
    }
    if (!game.IsSwapCollision(locals, {to, static_cast<size_t>(n)})) visit(next, p);
    int i = n - 1;
    while (i >= 0 && ++digit[i] == static_cast<int>(rows[i].size())) digit[i--] = 0;
    if (i < 0) return;
  }
}

}  // namespace hush
