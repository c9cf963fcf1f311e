// Reach-avoid preprocessing of appendix B: D' (joint states from which no
// policy reaches the target; exact graph reachability), the reachable joint
// states, and the absorbing end state that T u D' states enter by the end
// action epsilon.
#pragma once

#include <cstdint>
#include <vector>

#include "planning/markov_game.h"

namespace hush {

enum class StateClass : std::uint8_t {
  kUnreachable = 0,  // not reachable from the initial state before absorption
  kTransient = 1,    // reachable, outside T u D'
  kTarget = 2,       // reachable, in T
  kDeadEnd = 3,      // reachable, in D' (includes the avoid set)
};

struct ReachAvoidAnalysis {
  std::vector<StateClass> state_class;  // per joint state
  std::vector<int> transient;           // sorted joint indices of kTransient states
  std::vector<int> absorbing;           // sorted joint indices of kTarget and kDeadEnd states
  std::vector<int> transient_slot;      // joint index -> position in `transient`, or -1
  std::vector<std::uint8_t> can_reach_target;  // per joint state: not in D' (reachable or not)

  bool IsTransient(int s) const { return state_class[s] == StateClass::kTransient; }
  bool IsAbsorbing(int s) const {
    return state_class[s] == StateClass::kTarget || state_class[s] == StateClass::kDeadEnd;
  }
};

// Runs the analysis. Costs O(|S| * prod_i |neighbours_i|) time, O(|S|) memory.
ReachAvoidAnalysis AnalyzeReachAvoid(const MarkovGame& game);

// Calls visit(successor) for every joint state that some joint action can
// reach from `joint_state` (the product of the agents' neighbour sets), but
// for the steps that are collisions by a swap (MarkovGame::swaps_collide).
template <typename Visit>
void ForEachJointNeighbour(const MarkovGame& game, int joint_state, std::vector<int>& scratch,
                           Visit&& visit);

}  // namespace hush

#include "planning/internal/reach_avoid_inl.h"
