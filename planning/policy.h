// Policy: a stationary joint policy pi(a | s) with sparse rows, and its CSV
// form `state,action,probability` (public joint indices, nonzero rows only);
// PolicyRowFn, any policy as the rows it fills, and ImproperPolicyError, the
// error of a policy that never ends.
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "planning/markov_game.h"

namespace hush {

// Fills the dense row pi(. | s) (|A| entries) of a transient joint state.
using PolicyRowFn = std::function<void(int joint_state, std::span<double> row)>;

// A policy that does not end with probability 1: from a transient joint state
// it reaches from the initial state it can enter neither T nor the avoid set
// (possible when moves are deterministic, e.g. slip 0 or calibrated rows), so
// its occupancy measure and expected length are infinite. Such a policy can
// only come from outside (a policy CSV): bad input.
class ImproperPolicyError : public std::invalid_argument {
 public:
  ImproperPolicyError(const MarkovGame& game, int joint_state);
  int joint_state() const { return joint_state_; }

 private:
  int joint_state_;
};

struct PolicyEntry {
  int action = 0;
  double probability = 0.0;
};

class Policy {
 public:
  Policy() = default;
  // rows[s] lists the action probabilities of joint state s; an empty row means
  // "not defined here" (absorbing or unreachable states).
  Policy(int num_actions, std::vector<std::vector<PolicyEntry>> rows);

  int num_states() const { return static_cast<int>(row_start_.size()) - 1; }
  int num_actions() const { return num_actions_; }
  std::span<const PolicyEntry> Row(int state) const {
    return {entries_.data() + row_start_[state], entries_.data() + row_start_[state + 1]};
  }
  bool HasRow(int state) const { return row_start_[state + 1] > row_start_[state]; }
  // Dense probabilities of one row (|A| entries, zeros where not listed).
  void DenseRow(int state, std::span<double> out) const;

 private:
  int num_actions_ = 0;
  std::vector<int> row_start_{0};
  std::vector<PolicyEntry> entries_;
};

// The policy that is uniform over joint actions in every listed state.
Policy UniformPolicy(const MarkovGame& game, std::span<const int> states);

// The first line of every policy CSV hush writes, naming the game the policy
// belongs to (GameFingerprint says what the fingerprint covers), e.g.
//   # hush policy: agents 2, joint states 625, joint actions 25, game fnv1a64:1f0c...
// A `#` line, so pandas (comment='#') and numpy (loadtxt) skip it.
std::string PolicyCsvHeader(const MarkovGame& game);

// Writes PolicyCsvHeader(game), then `state,action,probability` and the rows
// (probability > 0) in state order, with 17 significant digits. `policy` must
// be a policy of `game`. Throws std::runtime_error on I/O failure.
void WritePolicyCsv(const Policy& policy, const MarkovGame& game,
                    const std::filesystem::path& path);

// Reads a policy CSV for `game`. Lines starting with `#` are comments; a
// PolicyCsvHeader line among them must name `game` (agents, joint states,
// joint actions and fingerprint). Files without it (older ones, the reference
// policies) are read by their shape alone. Throws std::invalid_argument naming
// file:line on a header of another game (saying what differs) or a malformed
// one, a malformed row, an index out of range, a duplicate (state, action), a
// row that does not sum to 1 within 1e-6 (rows are renormalized exactly), or
// no row for the game's initial joint state while it is neither target nor
// avoid (a policy of another game).
Policy ReadPolicyCsv(const std::filesystem::path& path, const MarkovGame& game);

}  // namespace hush
