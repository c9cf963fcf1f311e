// Policy: a stationary joint policy pi(a | s) with sparse rows, and its CSV
// form `state,action,probability` (public joint indices, nonzero rows only);
// PolicyRowFn, any policy as the rows it fills, and ImproperPolicyError, the
// error of a policy that never ends.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iterator>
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

// One row of a Policy: its entries by ascending action, as values.
class PolicyRow {
 public:
  PolicyRow(const double* probability, const int* action, int size)
      : probability_(probability), action_(action), size_(size) {}
  std::size_t size() const { return static_cast<std::size_t>(size_); }
  bool empty() const { return size_ == 0; }
  PolicyEntry operator[](int k) const {
    return {action_ != nullptr ? action_[k] : k, probability_[k]};
  }

  class Iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = PolicyEntry;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = PolicyEntry;
    Iterator(const PolicyRow* row, int k) : row_(row), k_(k) {}
    PolicyEntry operator*() const { return (*row_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return k_ != other.k_; }
    bool operator==(const Iterator& other) const { return k_ == other.k_; }

   private:
    const PolicyRow* row_;
    int k_;
  };
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size_}; }

 private:
  const double* probability_;
  const int* action_;  // nullptr: a full row, entry k is action k
  int size_;
};

class Policy {
 public:
  Policy() = default;
  // rows[s] lists the action probabilities of joint state s; an empty row means
  // "not defined here" (absorbing or unreachable states).
  Policy(int num_actions, std::vector<std::vector<PolicyEntry>> rows);
  // The rows of `states` (ascending) from dense probabilities, row k of
  // `dense` (num_actions entries) for states[k]; entries of probability 0
  // are dropped. Rows listing every action keep no action indices (8 bytes
  // an entry: four agents' soft policies list all 625), and `dense` becomes
  // the storage, so the policy costs no second copy.
  static Policy FromDense(int num_states, int num_actions, std::span<const int> states,
                          std::vector<double> dense);

  int num_states() const { return static_cast<int>(row_start_.size()) - 1; }
  int num_actions() const { return num_actions_; }
  PolicyRow Row(int state) const {
    const long long begin = row_start_[state];
    const int size = static_cast<int>(row_start_[state + 1] - begin);
    const int at = action_start_.empty() ? -1 : action_start_[state];
    return {probability_.data() + begin, at >= 0 ? action_.data() + at : nullptr, size};
  }
  bool HasRow(int state) const { return row_start_[state + 1] > row_start_[state]; }
  // Dense probabilities of one row (|A| entries, zeros where not listed).
  void DenseRow(int state, std::span<double> out) const;
  // Bytes held.
  double bytes() const;

 private:
  int num_actions_ = 0;
  std::vector<long long> row_start_{0};  // per state: first entry in probability_
  std::vector<double> probability_;
  // Per state: first entry of its actions in action_, -1 for a full row
  // (empty: every row sparse with actions from 0, i.e. none stored).
  std::vector<int> action_start_;
  std::vector<int> action_;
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
