#include "sim/world_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace hush {

WorldError::WorldError(const std::filesystem::path& file, int line, const std::string& message)
    : std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + message),
      file_(file),
      line_(line) {}

namespace {

class Parser {
 public:
  explicit Parser(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
    throw WorldError(file_, node.Mark().line + 1, message);
  }
  [[noreturn]] void FailAt(int line, const std::string& message) const {
    throw WorldError(file_, line, message);
  }

  void ExpectMap(const YAML::Node& node, const std::string& what,
                 const std::set<std::string>& allowed) const {
    if (!node.IsMap()) Fail(node, what + " must be a mapping");
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        Fail(entry.first, "unknown key `" + key + "` in " + what + " (allowed: " + list + ")");
      }
    }
  }

  template <typename T>
  T Get(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a scalar");
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(node, what + " has the wrong type: `" + node.Scalar() + "`");
    }
  }

  double Probability(const YAML::Node& node, const std::string& what) const {
    const double p = Get<double>(node, what);
    if (!(p >= 0.0 && p <= 1.0)) Fail(node, what + " must be a probability in [0, 1]");
    return p;
  }
  double NonNegative(const YAML::Node& node, const std::string& what) const {
    const double v = Get<double>(node, what);
    if (!(v >= 0.0) || !std::isfinite(v)) Fail(node, what + " must be a finite number >= 0");
    return v;
  }
  double Positive(const YAML::Node& node, const std::string& what) const {
    const double v = Get<double>(node, what);
    if (!(v > 0.0) || !std::isfinite(v)) Fail(node, what + " must be a finite number > 0");
    return v;
  }
  long long PositiveInt(const YAML::Node& node, const std::string& what) const {
    const long long v = Get<long long>(node, what);
    if (v <= 0) Fail(node, what + " must be a positive integer");
    return v;
  }
  std::string OneOf(const YAML::Node& node, const std::string& what,
                    const std::set<std::string>& values) const {
    const std::string v = Get<std::string>(node, what);
    if (!values.count(v)) {
      std::string list;
      for (const auto& k : values) list += (list.empty() ? "" : ", ") + k;
      Fail(node, what + " must be one of " + list + ", not `" + v + "`");
    }
    return v;
  }

  void ParseLayout(const YAML::Node& node, GridSpec& grid) const {
    if (!node.IsScalar()) Fail(node, "grid.layout must be a block of text rows (use `layout: |`)");
    // A literal block starts on the line after `layout: |`.
    grid.layout_line = node.Mark().line + 2;
    std::istringstream text(node.Scalar());
    std::string row_text;
    std::map<int, std::pair<int, int>> starts, goals;  // agent -> (row, col)
    std::map<int, int> start_lines, goal_lines;
    int row = 0;
    while (std::getline(text, row_text)) {
      const int line = grid.layout_line + row;
      std::istringstream tokens(row_text);
      std::string token;
      int col = 0;
      while (tokens >> token) {
        char terrain = '.';
        if (token == "M" || token == "W" || token == ".") {
          terrain = token[0];
        } else {
          // Markers S<k> (start of agent k) and G<k> (goal of agent k), e.g. S2G1.
          size_t k = 0;
          while (k < token.size()) {
            const char kind = token[k];
            size_t end = k + 1;
            while (end < token.size() && std::isdigit(static_cast<unsigned char>(token[end]))) ++end;
            if ((kind != 'S' && kind != 'G') || end == k + 1) {
              FailAt(line, "grid.layout: unknown cell `" + token +
                               "` (use `.`, `M`, `W`, or markers like S1, G2, S2G1)");
            }
            const int agent = std::stoi(token.substr(k + 1, end - k - 1));
            if (agent < 1) FailAt(line, "grid.layout: agents are numbered from 1");
            auto& where = kind == 'S' ? starts : goals;
            auto& lines = kind == 'S' ? start_lines : goal_lines;
            if (where.count(agent)) {
              FailAt(line, std::string("grid.layout: agent ") + std::to_string(agent) + " has two " +
                               (kind == 'S' ? "starts" : "goals"));
            }
            where[agent] = {row, col};
            lines[agent] = line;
            k = end;
          }
        }
        grid.terrain.push_back(terrain);
        ++col;
      }
      if (col == 0) continue;
      if (grid.cols == 0) grid.cols = col;
      if (col != grid.cols) {
        FailAt(line, "grid.layout: row has " + std::to_string(col) + " cells, expected " +
                         std::to_string(grid.cols));
      }
      ++row;
    }
    grid.rows = row;
    if (grid.rows == 0) Fail(node, "grid.layout is empty");
    const int agents = static_cast<int>(std::max(starts.empty() ? 0 : starts.rbegin()->first,
                                                 goals.empty() ? 0 : goals.rbegin()->first));
    if (agents == 0) return;  // agents may come from grid.agents
    for (int a = 1; a <= agents; ++a) {
      if (!starts.count(a)) Fail(node, "grid.layout: agent " + std::to_string(a) + " has no start S" + std::to_string(a));
      if (!goals.count(a)) Fail(node, "grid.layout: agent " + std::to_string(a) + " has no goal G" + std::to_string(a));
      GridAgentSpec spec;
      spec.start_row = starts[a].first;
      spec.start_col = starts[a].second;
      spec.goal_row = goals[a].first;
      spec.goal_col = goals[a].second;
      spec.start_line = start_lines[a];
      spec.goal_line = goal_lines[a];
      grid.agents.push_back(spec);
    }
  }

  // grid.agents: [{start: [row, col], goal: [row, col]}, ...] replaces the
  // layout's S/G markers (useful when a start and a goal share a cell).
  void ParseAgents(const YAML::Node& node, GridSpec& grid) const {
    if (!node.IsSequence() || node.size() == 0) Fail(node, "grid.agents must be a non-empty list");
    grid.agents.clear();
    int index = 0;
    for (const auto& item : node) {
      ++index;
      const std::string who = "grid.agents[" + std::to_string(index) + "]";
      ExpectMap(item, who, {"start", "goal"});
      GridAgentSpec spec;
      auto cell = [&](const char* key, int& row, int& col, int& line) {
        const YAML::Node at = item[key];
        if (!at) Fail(item, who + ": missing `" + key + "`");
        if (!at.IsSequence() || at.size() != 2) Fail(at, who + "." + key + " must be [row, col]");
        row = Get<int>(at[0], who + "." + key + " row");
        col = Get<int>(at[1], who + "." + key + " column");
        line = at.Mark().line + 1;
        if (row < 0 || row >= grid.rows || col < 0 || col >= grid.cols) {
          Fail(at, who + "." + key + " [" + std::to_string(row) + ", " + std::to_string(col) +
                       "] is outside the " + std::to_string(grid.rows) + " x " +
                       std::to_string(grid.cols) + " grid");
        }
      };
      cell("start", spec.start_row, spec.start_col, spec.start_line);
      cell("goal", spec.goal_row, spec.goal_col, spec.goal_line);
      grid.agents.push_back(spec);
    }
  }

  WorldSpec Parse() const {
    std::ifstream probe(file_);
    if (!probe) throw WorldError(file_, 0, "cannot open world file");
    YAML::Node root;
    try {
      root = YAML::LoadFile(file_.string());
    } catch (const YAML::ParserException& e) {
      throw WorldError(file_, e.mark.line + 1, "YAML syntax error: " + e.msg);
    }
    WorldSpec world;
    world.source = file_;
    if (!root || root.IsNull()) throw WorldError(file_, 1, "world file is empty");
    ExpectMap(root, "the world", {"name", "description", "grid", "synthesis", "evaluation"});
    if (root["name"]) world.name = Get<std::string>(root["name"], "name");
    if (world.name.empty()) world.name = file_.stem().string();
    if (root["description"]) world.description = Get<std::string>(root["description"], "description");

    const YAML::Node grid = root["grid"];
    if (!grid) throw WorldError(file_, 1, "missing `grid:` section");
    ExpectMap(grid, "grid", {"layout", "slip", "collision", "agents"});
    world.grid.line = grid.Mark().line + 1;
    if (!grid["layout"]) Fail(grid, "grid: missing `layout`");
    ParseLayout(grid["layout"], world.grid);
    if (grid["agents"]) ParseAgents(grid["agents"], world.grid);
    if (world.grid.agents.empty()) {
      Fail(grid["layout"], "grid has no agent (mark starts S1, S2, ... and goals G1, ... in the "
                           "layout, or list grid.agents)");
    }
    if (grid["slip"]) {
      world.grid.slip = Probability(grid["slip"], "grid.slip");
      if (world.grid.slip >= 1.0) Fail(grid["slip"], "grid.slip must be below 1");
    }
    if (grid["collision"]) {
      world.grid.collision = OneOf(grid["collision"], "grid.collision", {"same_cell", "adjacent"});
    }

    if (const YAML::Node s = root["synthesis"]) {
      ExpectMap(s, "synthesis",
                {"reach_weight", "length_weight", "correlation_weight", "iterations", "max_length",
                 "initial_guess", "baseline", "solver", "multistart", "starts"});
      SynthesisSpec& out = world.synthesis;
      if (s["reach_weight"]) out.reach_weight = Positive(s["reach_weight"], "synthesis.reach_weight");
      if (s["length_weight"]) out.length_weight = Positive(s["length_weight"], "synthesis.length_weight");
      if (s["correlation_weight"]) {
        out.correlation_weight = Positive(s["correlation_weight"], "synthesis.correlation_weight");
      }
      if (s["iterations"]) {
        out.iterations = static_cast<int>(NonNegative(s["iterations"], "synthesis.iterations"));
      }
      if (s["max_length"]) out.max_length = Positive(s["max_length"], "synthesis.max_length");
      if (s["baseline"]) out.baseline = OneOf(s["baseline"], "synthesis.baseline", {"greedy", "lp"});
      if (s["solver"]) out.solver = OneOf(s["solver"], "synthesis.solver", {"fast", "ipopt"});
      if (s["multistart"]) out.multistart = Get<bool>(s["multistart"], "synthesis.multistart");
      if (s["starts"]) out.starts = static_cast<int>(NonNegative(s["starts"], "synthesis.starts"));
      if (const YAML::Node g = s["initial_guess"]) {
        ExpectMap(g, "synthesis.initial_guess", {"length_weight", "entropy_weight", "max_length"});
        if (g["length_weight"]) {
          out.initial_length_weight = Positive(g["length_weight"], "initial_guess.length_weight");
        }
        if (g["entropy_weight"]) {
          out.initial_entropy_weight = Positive(g["entropy_weight"], "initial_guess.entropy_weight");
        }
        if (g["max_length"]) {
          out.initial_max_length = Positive(g["max_length"], "initial_guess.max_length");
        }
      }
    }

    if (const YAML::Node e = root["evaluation"]) {
      ExpectMap(e, "evaluation",
                {"episodes", "max_steps", "seed", "q", "loss_probability", "believed_end"});
      EvaluationSpec& out = world.evaluation;
      if (e["episodes"]) out.episodes = PositiveInt(e["episodes"], "evaluation.episodes");
      if (e["max_steps"]) out.max_steps = static_cast<int>(PositiveInt(e["max_steps"], "evaluation.max_steps"));
      if (e["seed"]) out.seed = Get<unsigned long long>(e["seed"], "evaluation.seed");
      if (e["loss_probability"]) {
        out.loss_probability = Probability(e["loss_probability"], "evaluation.loss_probability");
      }
      if (e["believed_end"]) {
        out.believed_end = OneOf(e["believed_end"], "evaluation.believed_end",
                                 {"uniform", "stay", "resample"});
      }
      if (e["q"]) {
        if (!e["q"].IsSequence() || e["q"].size() == 0) Fail(e["q"], "evaluation.q must be a non-empty list");
        out.q.clear();
        for (const auto& item : e["q"]) out.q.push_back(Probability(item, "evaluation.q entry"));
      }
    }
    return world;
  }

 private:
  std::filesystem::path file_;
};

}  // namespace

WorldSpec LoadWorld(const std::filesystem::path& path) { return Parser(path).Parse(); }

}  // namespace hush
