#include "planning/markov_game.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hush {

LocalMdp::LocalMdp(int num_states, int num_actions, const std::vector<std::vector<Successor>>& rows)
    : num_states_(num_states), num_actions_(num_actions) {
  if (num_states <= 0 || num_actions <= 0 ||
      rows.size() != static_cast<size_t>(num_states) * num_actions) {
    throw std::invalid_argument("LocalMdp: rows must have num_states * num_actions entries");
  }
  // Flatten the rows and check that each is a distribution.
  row_start_.reserve(rows.size() + 1);
  row_start_.push_back(0);
  for (size_t row = 0; row < rows.size(); ++row) {
    double sum = 0.0;
    for (const Successor& next : rows[row]) {
      if (next.state < 0 || next.state >= num_states || !(next.probability > 0.0)) {
        throw std::invalid_argument("LocalMdp: successor out of range or without probability");
      }
      sum += next.probability;
      successors_.push_back(next);
    }
    if (std::abs(sum - 1.0) > 1e-12) {
      throw std::invalid_argument("LocalMdp: transition row " + std::to_string(row) + " sums to " +
                                  std::to_string(sum));
    }
    row_start_.push_back(static_cast<int>(successors_.size()));
  }

  // Neighbour lists, dense neighbour blocks and transition entropies.
  neighbour_start_.push_back(0);
  block_start_.push_back(0);
  transition_entropy_.assign(rows.size(), 0.0);
  for (int s = 0; s < num_states; ++s) {
    std::vector<int> around;
    for (int a = 0; a < num_actions; ++a) {
      for (const Successor& next : Successors(s, a)) around.push_back(next.state);
    }
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    neighbours_.insert(neighbours_.end(), around.begin(), around.end());
    neighbour_start_.push_back(static_cast<int>(neighbours_.size()));

    const size_t width = around.size();
    std::vector<double> block(num_actions * width, 0.0);
    for (int a = 0; a < num_actions; ++a) {
      double entropy = 0.0;
      for (const Successor& next : Successors(s, a)) {
        const size_t k =
            std::lower_bound(around.begin(), around.end(), next.state) - around.begin();
        block[a * width + k] += next.probability;
        entropy -= next.probability * std::log(next.probability);
      }
      transition_entropy_[s * num_actions + a] = entropy;
    }
    block_.insert(block_.end(), block.begin(), block.end());
    block_start_.push_back(static_cast<int>(block_.size()));
  }
}

MarkovGame::MarkovGame(std::vector<LocalMdp> agents, std::vector<int> initial_local_states,
                       std::vector<std::uint8_t> target, std::vector<AvoidCause> avoid,
                       bool swaps_collide)
    : agents_(std::move(agents)),
      initial_local_states_(std::move(initial_local_states)),
      target_(std::move(target)),
      avoid_(std::move(avoid)),
      swaps_collide_(swaps_collide) {
  if (agents_.empty() || initial_local_states_.size() != agents_.size()) {
    throw std::invalid_argument("MarkovGame: need one initial state per agent");
  }
  // Strides, agent 0 most significant.
  const int n = num_agents();
  state_stride_.assign(n, 1);
  action_stride_.assign(n, 1);
  long long states = 1;
  long long actions = 1;
  for (int i = n - 1; i >= 0; --i) {
    state_stride_[i] = static_cast<int>(states);
    action_stride_[i] = static_cast<int>(actions);
    states *= agents_[i].num_states();
    actions *= agents_[i].num_actions();
    if (states > std::numeric_limits<int>::max() / 2 ||
        actions > std::numeric_limits<int>::max() / 2) {
      throw std::invalid_argument("MarkovGame: joint space too large");
    }
  }
  num_joint_states_ = static_cast<int>(states);
  num_joint_actions_ = static_cast<int>(actions);
  // Local action digits of every joint action, so hot loops need no division.
  local_action_.resize(static_cast<size_t>(num_joint_actions_) * n);
  for (int a = 0; a < num_joint_actions_; ++a) {
    for (int i = 0; i < n; ++i) {
      local_action_[static_cast<size_t>(a) * n + i] =
          (a / action_stride_[i]) % agents_[i].num_actions();
    }
  }
  if (target_.size() != static_cast<size_t>(num_joint_states_) ||
      avoid_.size() != static_cast<size_t>(num_joint_states_)) {
    throw std::invalid_argument("MarkovGame: target and avoid need one entry per joint state");
  }
  for (int i = 0; i < n; ++i) {
    if (initial_local_states_[i] < 0 || initial_local_states_[i] >= agents_[i].num_states()) {
      throw std::invalid_argument("MarkovGame: initial state out of range");
    }
  }
  initial_state_ = EncodeState(initial_local_states_);
  CheckSwapStates();
}

void MarkovGame::CheckSwapStates() const {
  for (int i = 1; swaps_collide_ && i < num_agents(); ++i) {
    if (agents_[i].num_states() != agents_[0].num_states()) {
      throw std::invalid_argument("MarkovGame: swap collisions need one local state space");
    }
  }
}

MarkovGame MarkovGame::WithSwapCollisions() const {
  MarkovGame copy = *this;
  copy.swaps_collide_ = true;
  copy.CheckSwapStates();
  return copy;
}

void MarkovGame::DecodeState(int joint_state, std::span<int> locals) const {
  for (int i = num_agents() - 1; i >= 0; --i) {
    const int size = agents_[i].num_states();
    locals[i] = joint_state % size;
    joint_state /= size;
  }
}

}  // namespace hush
