#include "planning/reach_avoid.h"

#include <deque>

namespace hush {

ReachAvoidAnalysis AnalyzeReachAvoid(const MarkovGame& game) {
  const int num_states = game.num_joint_states();
  ReachAvoidAnalysis result;
  std::vector<int> scratch;

  // Backward closure from T through non-avoid states, as a fixpoint over the
  // forward edges (memory stays O(|S|)); the complement is D'.
  result.can_reach_target.assign(num_states, 0);
  for (int s = 0; s < num_states; ++s) result.can_reach_target[s] = game.IsTarget(s) ? 1 : 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < num_states; ++s) {
      if (result.can_reach_target[s] || game.IsAvoid(s)) continue;
      bool reaches = false;
      ForEachJointNeighbour(game, s, scratch,
                            [&](int next) { reaches = reaches || result.can_reach_target[next]; });
      if (reaches) {
        result.can_reach_target[s] = 1;
        changed = true;
      }
    }
  }

  std::deque<int> frontier;
  // Forward search from the initial state; absorbing states are not expanded.
  result.state_class.assign(num_states, StateClass::kUnreachable);
  auto classify = [&](int s) {
    if (game.IsTarget(s)) return StateClass::kTarget;
    if (!result.can_reach_target[s]) return StateClass::kDeadEnd;
    return StateClass::kTransient;
  };
  const int start = game.initial_state();
  result.state_class[start] = classify(start);
  frontier.push_back(start);
  while (!frontier.empty()) {
    const int s = frontier.front();
    frontier.pop_front();
    if (result.state_class[s] != StateClass::kTransient) continue;
    ForEachJointNeighbour(game, s, scratch, [&](int next) {
      if (result.state_class[next] != StateClass::kUnreachable) return;
      result.state_class[next] = classify(next);
      frontier.push_back(next);
    });
  }

  result.transient_slot.assign(num_states, -1);
  for (int s = 0; s < num_states; ++s) {
    if (result.state_class[s] == StateClass::kTransient) {
      result.transient_slot[s] = static_cast<int>(result.transient.size());
      result.transient.push_back(s);
    } else if (result.IsAbsorbing(s)) {
      result.absorbing.push_back(s);
    }
  }
  return result;
}

}  // namespace hush
