#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "api/hush.h"
#include "sim/setting_text.h"

namespace hush {
namespace {

// How a metric counts its episodes.
struct Metric {
  MetricInfo info;
  long long (*count)(const WorldStatistics&);
};

const std::vector<Metric>& Metrics() {
  static const std::vector<Metric> metrics = {
      {{"success", "physics episodes that ended with every robot in its goal cell"},
       [](const WorldStatistics& s) { return s.physics.successes; }},
      {{"success.grid", "grid episodes that reached the target"},
       [](const WorldStatistics& s) { return s.grid.successes; }},
      {{"failure_rate", "physics episodes that did not succeed"},
       [](const WorldStatistics& s) { return s.physics.episodes - s.physics.successes; }},
      {{"collision_rate", "physics episodes ended by robots touching"},
       [](const WorldStatistics& s) { return s.physics.contact; }},
      {{"separation_rate", "physics episodes ended by a gap below min_separation"},
       [](const WorldStatistics& s) { return s.physics.separation; }},
      {{"water_rate", "physics episodes ended by a robot entering water"},
       [](const WorldStatistics& s) { return s.physics.water; }},
      {{"stuck_rate", "physics episodes ended stuck"},
       [](const WorldStatistics& s) { return s.physics.stuck; }},
      {{"timeout_rate", "physics episodes that ran out of epochs"},
       [](const WorldStatistics& s) { return s.physics.timeout; }},
      {{"swap_rate", "physics contacts while the grid step swapped the pair"},
       [](const WorldStatistics& s) { return s.physics.swap_contacts; }},
      {{"swap_rate.grid", "grid episodes ended by two agents swapping cells"},
       [](const WorldStatistics& s) { return s.grid.swaps; }},
      {{"collision_rate.grid", "grid episodes ended by a collision (swaps included)"},
       [](const WorldStatistics& s) { return s.grid.collisions; }},
      {{"water_rate.grid", "grid episodes ended in water"},
       [](const WorldStatistics& s) { return s.grid.water; }},
      {{"timeout_rate.grid", "grid episodes that ran out of steps"},
       [](const WorldStatistics& s) { return s.grid.timeouts; }},
  };
  return metrics;
}

const Metric* FindMetric(std::string_view name) {
  for (const Metric& m : Metrics()) {
    if (name == m.info.name) return &m;
  }
  return nullptr;
}

std::string MetricNames() {
  std::string names;
  for (const Metric& m : Metrics()) names += (names.empty() ? "" : ", ") + std::string(m.info.name);
  return names;
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  return text;
}

const char* Symbol(Expectation::Op op) {
  switch (op) {
    case Expectation::Op::kAtLeast:
      return ">=";
    case Expectation::Op::kAbove:
      return ">";
    case Expectation::Op::kAtMost:
      return "<=";
    case Expectation::Op::kBelow:
      return "<";
  }
  return "?";
}

}  // namespace

Expectation ParseExpectation(std::string_view text) {
  const std::string where = "--expect " + Quoted(text) + ": ";
  const size_t at = text.find_first_of("<>");
  if (at == std::string_view::npos) {
    throw std::invalid_argument(where + "needs METRIC OP VALUE, OP one of >= > <= <");
  }
  Expectation e;
  e.text = std::string(text);
  const bool equal = at + 1 < text.size() && text[at + 1] == '=';
  e.op = text[at] == '>' ? (equal ? Expectation::Op::kAtLeast : Expectation::Op::kAbove)
                         : (equal ? Expectation::Op::kAtMost : Expectation::Op::kBelow);
  e.metric = std::string(Trim(text.substr(0, at)));
  if (!FindMetric(e.metric)) {
    throw std::invalid_argument(where + "unknown metric " + Quoted(e.metric) +
                                "; the metrics are " + MetricNames());
  }
  std::string error;
  const std::optional<double> value =
      ParseReal(Trim(text.substr(at + (equal ? 2 : 1))), 0.0, 1.0, error);
  if (!value) throw std::invalid_argument(where + "the threshold " + error);
  e.threshold = *value;
  return e;
}

const std::vector<MetricInfo>& ExpectationMetrics() {
  static const std::vector<MetricInfo> infos = [] {
    std::vector<MetricInfo> list;
    for (const Metric& m : Metrics()) list.push_back(m.info);
    return list;
  }();
  return infos;
}

Fraction FigureOf(const WorldStatistics& statistics, std::string_view metric) {
  const Metric* m = FindMetric(metric);
  if (!m) throw std::invalid_argument("unknown metric " + Quoted(metric));
  Fraction f;
  f.count = m->count(statistics);
  f.episodes = statistics.episodes;
  f.value = f.episodes > 0 ? static_cast<double>(f.count) / f.episodes : 0.0;
  WilsonInterval(f.count, f.episodes, f.low, f.high);
  return f;
}

ExpectationResult Check(const Expectation& expectation, const WorldStatistics& statistics) {
  ExpectationResult result{expectation, FigureOf(statistics, expectation.metric), false};
  const Fraction& f = result.figure;
  const double t = expectation.threshold;
  switch (expectation.op) {
    case Expectation::Op::kAtLeast:
      result.holds = f.low >= t;
      break;
    case Expectation::Op::kAbove:
      result.holds = f.low > t;
      break;
    case Expectation::Op::kAtMost:
      result.holds = f.high <= t;
      break;
    case Expectation::Op::kBelow:
      result.holds = f.high < t;
      break;
  }
  return result;
}

std::string Describe(const ExpectationResult& result) {
  const Expectation& e = result.expectation;
  const Fraction& f = result.figure;
  char text[256];
  std::snprintf(text, sizeof text, "%s %s %g: %.4f [%.4f, %.4f] of %lld episodes: %s",
                e.metric.c_str(), Symbol(e.op), e.threshold, f.value, f.low, f.high, f.episodes,
                result.holds ? "holds" : "FAILS");
  return text;
}

}  // namespace hush
