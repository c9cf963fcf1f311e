#include "planning/policy.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "base/line_writer.h"
#include "planning/game_fingerprint.h"

namespace hush {

namespace {

std::string NeverEndsMessage(const MarkovGame& game, int joint_state) {
  std::vector<int> locals(game.num_agents());
  game.DecodeState(joint_state, locals);
  std::ostringstream text;
  text << "the policy never ends: it reaches joint state " << joint_state << " (local states";
  for (int local : locals) text << ' ' << local;
  text << ") and from there neither the target nor the avoid set, so its expected length is "
          "infinite; a policy must end with probability 1";
  return text.str();
}

}  // namespace

ImproperPolicyError::ImproperPolicyError(const MarkovGame& game, int joint_state)
    : std::invalid_argument(NeverEndsMessage(game, joint_state)), joint_state_(joint_state) {}

Policy::Policy(int num_actions, std::vector<std::vector<PolicyEntry>> rows)
    : num_actions_(num_actions) {
  row_start_.reserve(rows.size() + 1);
  action_start_.reserve(rows.size());
  for (auto& row : rows) {
    std::sort(row.begin(), row.end(),
              [](const PolicyEntry& a, const PolicyEntry& b) { return a.action < b.action; });
    const bool full = static_cast<int>(row.size()) == num_actions;
    action_start_.push_back(full ? -1 : static_cast<int>(action_.size()));
    for (const PolicyEntry& e : row) {
      probability_.push_back(e.probability);
      if (!full) action_.push_back(e.action);
    }
    row_start_.push_back(static_cast<long long>(probability_.size()));
    std::vector<PolicyEntry>().swap(row);
  }
}

Policy Policy::FromDense(int num_states, int num_actions, std::span<const int> states,
                         std::vector<double> dense) {
  Policy policy;
  policy.num_actions_ = num_actions;
  policy.row_start_.assign(static_cast<size_t>(num_states) + 1, 0);
  policy.action_start_.assign(num_states, -1);
  // Compacts `dense` in place: row k's kept entries move down to `kept`.
  size_t kept = 0;
  size_t next = 0;
  for (int s = 0; s < num_states; ++s) {
    if (next < states.size() && states[next] == s) {
      const double* row = dense.data() + next * num_actions;
      int positive = 0;
      for (int a = 0; a < num_actions; ++a) positive += row[a] > 0.0 ? 1 : 0;
      if (positive < num_actions) {
        policy.action_start_[s] = static_cast<int>(policy.action_.size());
        for (int a = 0; a < num_actions; ++a) {
          if (row[a] > 0.0) policy.action_.push_back(a);
        }
      }
      for (int a = 0; a < num_actions; ++a) {
        if (row[a] > 0.0) dense[kept++] = row[a];
      }
      ++next;
    }
    policy.row_start_[s + 1] = static_cast<long long>(kept);
  }
  dense.resize(kept);
  policy.probability_ = std::move(dense);
  return policy;
}

double Policy::bytes() const {
  return 8.0 * static_cast<double>(row_start_.size() + probability_.size()) +
         4.0 * static_cast<double>(action_start_.size() + action_.size());
}

void Policy::DenseRow(int state, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  for (const PolicyEntry e : Row(state)) out[e.action] = e.probability;
}

Policy UniformPolicy(const MarkovGame& game, std::span<const int> states) {
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  const int actions = game.num_joint_actions();
  for (int s : states) {
    rows[s].resize(actions);
    for (int a = 0; a < actions; ++a) rows[s][a] = {a, 1.0 / actions};
  }
  return Policy(actions, std::move(rows));
}

std::string PolicyCsvHeader(const MarkovGame& game) {
  return "# hush policy: agents " + std::to_string(game.num_agents()) + ", joint states " +
         std::to_string(game.num_joint_states()) + ", joint actions " +
         std::to_string(game.num_joint_actions()) + ", game " +
         FingerprintText(GameFingerprint(game));
}

void WritePolicyCsv(const Policy& policy, const MarkovGame& game,
                    const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) {
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  }
  std::fputs((PolicyCsvHeader(game) + "\n").c_str(), file);
  std::fputs("state,action,probability\n", file);
  {
    LineWriter out(file);
    for (int s = 0; s < policy.num_states(); ++s) {
      for (const PolicyEntry e : policy.Row(s)) {
        if (e.probability <= 0.0) continue;
        out.Put(s).Put(',').Put(e.action).Put(',').Put(e.probability).Put('\n');
      }
    }
  }
  // A failed earlier write (a full disk) sets the error flag even when the
  // final flush works; errno then still holds its reason.
  const bool write_failed = std::ferror(file) != 0;
  const int write_error = errno;
  if (std::fclose(file) != 0 || write_failed) {
    const int error = write_failed ? write_error : errno;
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             (error ? std::strerror(error) : "an I/O error"));
  }
}

namespace {

template <typename T>
bool ParseField(std::string_view text, T& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

constexpr std::string_view kHeaderPrefix = "# hush policy:";

// The game a PolicyCsvHeader line names.
struct HeaderGame {
  long long agents = 0;
  long long states = 0;
  long long actions = 0;
  std::string fingerprint;
};

// Parses a PolicyCsvHeader line; nothing when it is malformed.
std::optional<HeaderGame> ParseHeader(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  HeaderGame game;
  char fingerprint[32] = {};
  int consumed = 0;
  const std::string text(line);
  const int fields =
      std::sscanf(text.c_str(),
                  "# hush policy: agents %lld, joint states %lld, joint actions %lld, game %24s%n",
                  &game.agents, &game.states, &game.actions, fingerprint, &consumed);
  if (fields != 4 || consumed != static_cast<int>(text.size())) return std::nullopt;
  game.fingerprint = fingerprint;
  return game;
}

// What differs between the header's game and `game`, "" when nothing.
std::string HeaderDifferences(const HeaderGame& header, const MarkovGame& game) {
  std::string differences;
  auto compare = [&](const char* what, const std::string& file, const std::string& world) {
    if (file == world) return;
    if (!differences.empty()) differences += ", ";
    differences += std::string(what) + " " + file + " (the world's game: " + world + ")";
  };
  compare("agents", std::to_string(header.agents), std::to_string(game.num_agents()));
  compare("joint states", std::to_string(header.states), std::to_string(game.num_joint_states()));
  compare("joint actions", std::to_string(header.actions),
          std::to_string(game.num_joint_actions()));
  compare("game fingerprint", header.fingerprint, FingerprintText(GameFingerprint(game)));
  return differences;
}

// Reads the rows of a policy CSV, checking the header and each row.
class PolicyCsvReader {
 public:
  PolicyCsvReader(const std::filesystem::path& path, const MarkovGame& game)
      : path_(path),
        game_(game),
        rows_(game.num_joint_states()),
        first_line_(game.num_joint_states(), 0) {}

  Policy Read() {
    std::ifstream in(path_);
    if (!in) {
      throw std::invalid_argument(path_.string() +
                                  ": cannot open policy file: " + std::strerror(errno) +
                                  " (a policy is a CSV file, or baseline or min_dependency)");
    }
    std::string line;
    bool columns_seen = false;
    while (std::getline(in, line)) {
      ++line_number_;
      if (line.empty() || line == "\r") continue;
      if (line.front() == '#') {
        Comment(line, columns_seen);
        continue;
      }
      if (!columns_seen && line.rfind("state", 0) == 0) {
        columns_seen = true;
        continue;
      }
      columns_seen = true;
      Row(line);
    }
    Normalize();
    CheckInitialRow();
    return Policy(game_.num_joint_actions(), std::move(rows_));
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(path_.string() + ":" + std::to_string(line_number_) + ": " + what);
  }

  // A `#` line: the header, before the rows, must name the world's game.
  void Comment(const std::string& line, bool columns_seen) {
    if (line.rfind(kHeaderPrefix, 0) != 0) return;
    if (columns_seen) Fail("the `# hush policy:` header must come before the rows");
    const std::optional<HeaderGame> header = ParseHeader(line);
    if (!header) {
      Fail(
          "malformed header; expected `# hush policy: agents N, joint states N, joint actions N, "
          "game fnv1a64:HEX`");
    }
    const std::string differences = HeaderDifferences(*header, game_);
    if (differences.empty()) return;
    const bool same_shape = differences.rfind("game fingerprint", 0) == 0;
    Fail("the policy belongs to another game: " + differences +
         "; synthesize a policy for this world (hush synthesize WORLD --out DIR)" +
         (same_shape ? ", or delete this line to run it on this game's states anyway" : ""));
  }

  // One `state,action,probability` row.
  void Row(const std::string& line) {
    const size_t c1 = line.find(',');
    const size_t c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
    if (c2 == std::string::npos) Fail("expected `state,action,probability`");
    int state = 0, action = 0;
    double probability = 0.0;
    const std::string_view view(line);
    if (!ParseField(view.substr(0, c1), state)) Fail("state is not an integer");
    if (!ParseField(view.substr(c1 + 1, c2 - c1 - 1), action)) Fail("action is not an integer");
    if (!ParseField(view.substr(c2 + 1), probability)) Fail("probability is not a number");
    const int num_states = game_.num_joint_states();
    const int num_actions = game_.num_joint_actions();
    if (state < 0 || state >= num_states) {
      Fail("state " + std::to_string(state) + " outside [0, " + std::to_string(num_states) + ")");
    }
    if (action < 0 || action >= num_actions) {
      Fail("action " + std::to_string(action) + " outside [0, " + std::to_string(num_actions) +
           ")");
    }
    if (!(probability >= 0.0 && probability <= 1.0 + 1e-9)) Fail("probability outside [0, 1]");
    if (rows_[state].empty()) first_line_[state] = line_number_;
    for (const PolicyEntry& e : rows_[state]) {
      if (e.action == action) Fail("duplicate row for state " + std::to_string(state));
    }
    if (probability > 0.0) rows_[state].push_back({action, probability});
  }

  // Every listed row must be a distribution; renormalize away rounding.
  void Normalize() {
    for (int s = 0; s < game_.num_joint_states(); ++s) {
      if (rows_[s].empty()) continue;
      double sum = 0.0;
      for (const PolicyEntry& e : rows_[s]) sum += e.probability;
      if (std::abs(sum - 1.0) > 1e-6) {
        line_number_ = first_line_[s];
        Fail("probabilities of state " + std::to_string(s) + " sum to " + std::to_string(sum));
      }
      for (PolicyEntry& e : rows_[s]) e.probability /= sum;
    }
  }

  // A policy of this game acts where every episode begins.
  void CheckInitialRow() const {
    const int initial = game_.initial_state();
    if (!rows_[initial].empty() || game_.IsTarget(initial) || game_.IsAvoid(initial)) return;
    throw std::invalid_argument(
        path_.string() + ": no row for the world's initial joint state " + std::to_string(initial) +
        ": the policy is not one of this world's game (" + std::to_string(game_.num_agents()) +
        " agents, " + std::to_string(game_.num_joint_states()) + " joint states, " +
        std::to_string(game_.num_joint_actions()) + " joint actions)");
  }

  const std::filesystem::path& path_;
  const MarkovGame& game_;
  std::vector<std::vector<PolicyEntry>> rows_;
  std::vector<int> first_line_;
  int line_number_ = 0;
};

}  // namespace

Policy ReadPolicyCsv(const std::filesystem::path& path, const MarkovGame& game) {
  return PolicyCsvReader(path, game).Read();
}

}  // namespace hush
