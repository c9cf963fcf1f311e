#include "planning/policy.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

namespace hush {

Policy::Policy(int num_actions, std::vector<std::vector<PolicyEntry>> rows)
    : num_actions_(num_actions) {
  row_start_.reserve(rows.size() + 1);
  for (auto& row : rows) {
    std::sort(row.begin(), row.end(),
              [](const PolicyEntry& a, const PolicyEntry& b) { return a.action < b.action; });
    entries_.insert(entries_.end(), row.begin(), row.end());
    row_start_.push_back(static_cast<int>(entries_.size()));
  }
}

void Policy::DenseRow(int state, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  for (const PolicyEntry& e : Row(state)) out[e.action] = e.probability;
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

void WritePolicyCsv(const Policy& policy, const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("cannot write " + path.string());
  std::fputs("state,action,probability\n", file);
  for (int s = 0; s < policy.num_states(); ++s) {
    for (const PolicyEntry& e : policy.Row(s)) {
      if (e.probability > 0.0) std::fprintf(file, "%d,%d,%.17g\n", s, e.action, e.probability);
    }
  }
  // A failed earlier write (a full disk) sets the error flag even when the
  // final flush works.
  const bool write_failed = std::ferror(file) != 0;
  if (std::fclose(file) != 0 || write_failed) {
    throw std::runtime_error("cannot write " + path.string());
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

}  // namespace

Policy ReadPolicyCsv(const std::filesystem::path& path, const MarkovGame& game) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open policy file");
  const int num_states = game.num_joint_states();
  const int num_actions = game.num_joint_actions();
  std::vector<std::vector<PolicyEntry>> rows(num_states);
  std::vector<int> first_line(num_states, 0);
  std::string line;
  int line_number = 0;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(path.string() + ":" + std::to_string(line_number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    if (line_number == 1 && line.rfind("state", 0) == 0) continue;
    const size_t c1 = line.find(',');
    const size_t c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
    if (c2 == std::string::npos) fail("expected `state,action,probability`");
    int state = 0, action = 0;
    double probability = 0.0;
    const std::string_view view(line);
    if (!ParseField(view.substr(0, c1), state)) fail("state is not an integer");
    if (!ParseField(view.substr(c1 + 1, c2 - c1 - 1), action)) fail("action is not an integer");
    if (!ParseField(view.substr(c2 + 1), probability)) fail("probability is not a number");
    if (state < 0 || state >= num_states) {
      fail("state " + std::to_string(state) + " outside [0, " + std::to_string(num_states) + ")");
    }
    if (action < 0 || action >= num_actions) {
      fail("action " + std::to_string(action) + " outside [0, " + std::to_string(num_actions) +
           ")");
    }
    if (!(probability >= 0.0 && probability <= 1.0 + 1e-9)) fail("probability outside [0, 1]");
    if (rows[state].empty()) first_line[state] = line_number;
    for (const PolicyEntry& e : rows[state]) {
      if (e.action == action) fail("duplicate row for state " + std::to_string(state));
    }
    if (probability > 0.0) rows[state].push_back({action, probability});
  }
  // Every listed row must be a distribution; renormalize away rounding.
  for (int s = 0; s < num_states; ++s) {
    if (rows[s].empty()) continue;
    double sum = 0.0;
    for (const PolicyEntry& e : rows[s]) sum += e.probability;
    if (std::abs(sum - 1.0) > 1e-6) {
      line_number = first_line[s];
      fail("probabilities of state " + std::to_string(s) + " sum to " + std::to_string(sum));
    }
    for (PolicyEntry& e : rows[s]) e.probability /= sum;
  }
  return Policy(num_actions, std::move(rows));
}

}  // namespace hush
