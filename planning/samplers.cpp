#include "planning/samplers.h"

namespace hush {

JointPolicySampler::JointPolicySampler(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                       const Policy& policy)
    : num_joint_actions_(game.num_joint_actions()) {
  const int states = game.num_joint_states();
  start_.assign(states, -1);
  count_.assign(states, 0);
  value_start_.assign(states, -1);
  long long slots = 0;
  for (int s = 0; s < states; ++s) {
    if (!analysis.IsTransient(s) || s >= policy.num_states() || !policy.HasRow(s)) continue;
    slots += static_cast<long long>(policy.Row(s).size());
  }
  threshold_.reserve(slots);
  alias_.reserve(slots);
  for (int s = 0; s < states; ++s) {
    if (!analysis.IsTransient(s) || s >= policy.num_states() || !policy.HasRow(s)) continue;
    start_[s] = static_cast<long long>(threshold_.size());
    count_[s] = static_cast<int>(policy.Row(s).size());
    AddRow(s, policy.Row(s));
  }
}

// Vose's alias method: slot k keeps its own action with probability
// threshold[k] and takes alias[k] otherwise.
void JointPolicySampler::AddRow(int joint_state, PolicyRow row) {
  const int n = static_cast<int>(row.size());
  std::vector<double> scaled(n);
  std::vector<int> small, large;
  for (int k = 0; k < n; ++k) {
    scaled[k] = row[k].probability * n;
    (scaled[k] < 1.0 ? small : large).push_back(k);
  }
  std::vector<double> threshold(n, 1.0);
  std::vector<int> alias(n);
  for (int k = 0; k < n; ++k) alias[k] = k;
  while (!small.empty() && !large.empty()) {
    const int lo = small.back();
    small.pop_back();
    const int hi = large.back();
    threshold[lo] = scaled[lo];
    alias[lo] = hi;
    scaled[hi] -= 1.0 - scaled[lo];
    if (scaled[hi] < 1.0) {
      large.pop_back();
      small.push_back(hi);
    }
  }
  // A row of every action needs no action of its own per slot.
  const bool full = n == num_joint_actions_;
  if (!full) value_start_[joint_state] = static_cast<int>(value_.size());
  for (int k = 0; k < n; ++k) {
    threshold_.push_back(threshold[k]);
    alias_.push_back(row[alias[k]].action);
    if (!full) value_.push_back(row[k].action);
  }
}

LocalTransitionSampler::LocalTransitionSampler(const MarkovGame& game) {
  agents_.resize(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    const LocalMdp& mdp = game.agent(i);
    Tables& table = agents_[i];
    table.num_actions = mdp.num_actions();
    for (int s = 0; s < mdp.num_states(); ++s) {
      for (int a = 0; a < mdp.num_actions(); ++a) {
        table.start.push_back(static_cast<int>(table.next.size()));
        double total = 0.0;
        for (const Successor& next : mdp.Successors(s, a)) {
          total += next.probability;
          table.cumulative.push_back(total);
          table.next.push_back(next.state);
        }
        table.cumulative.back() = 2.0;  // the last successor catches rounding
      }
    }
  }
}

}  // namespace hush
