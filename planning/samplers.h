// Samplers for Monte Carlo execution on a MarkovGame: a joint policy's action
// distributions (Vose alias tables, O(1) per draw) and the agents' local
// transitions T^i(s^i, a^i, .) (cumulative tables). Both are read-only after
// construction, so one instance serves every thread.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "base/random.h"
#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"

namespace hush {

// Draws joint actions from pi(. | s).
class JointPolicySampler {
 public:
  // The policy's rows are used on transient states; every other state (no
  // row, absorbing, unreachable) acts uniformly: the paper's convention.
  JointPolicySampler(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                     const Policy& policy);

  // A joint action drawn from pi(. | joint_state).
  int Sample(int joint_state, RandomStream& random) const {
    const int n = count_[joint_state];
    if (n == 0) return random.Below(num_joint_actions_);
    const double u = random.Uniform() * n;
    const int k = std::min(n - 1, static_cast<int>(u));
    const long long slot = start_[joint_state] + k;
    if ((u - k) < threshold_[slot]) {
      const int values = value_start_[joint_state];
      return values < 0 ? k : value_[values + k];
    }
    return alias_[slot];
  }

 private:
  void AddRow(int joint_state, PolicyRow row);

  int num_joint_actions_;
  std::vector<long long> start_;   // per joint state: first slot, -1 if none
  std::vector<int> count_;         // per joint state: slots (0: uniform)
  std::vector<int> value_start_;   // per joint state: first of its actions in value_, -1:
                                   // a row of every action (slot k is action k)
  std::vector<double> threshold_;  // per slot
  std::vector<int> alias_;         // per slot
  std::vector<int> value_;         // per slot of a row that lists some actions only
};

// Draws an agent's successor local state.
class LocalTransitionSampler {
 public:
  explicit LocalTransitionSampler(const MarkovGame& game);

  // A successor of `agent`'s local `state` under its local `action`.
  int Sample(int agent, int state, int action, RandomStream& random) const {
    const Tables& table = agents_[agent];
    const double u = random.Uniform();
    int k = table.start[state * table.num_actions + action];
    while (table.cumulative[k] <= u) ++k;
    return table.next[k];
  }

 private:
  struct Tables {
    int num_actions = 0;
    std::vector<int> start;          // per (s, a): first successor slot
    std::vector<double> cumulative;  // per slot: P(successor index <= slot)
    std::vector<int> next;           // per slot: the successor state
  };
  std::vector<Tables> agents_;
};

}  // namespace hush
