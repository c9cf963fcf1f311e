#include "sim/world_file.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "sim/setting_text.h"

namespace hush {

WorldError::WorldError(const std::filesystem::path& file, int line, const std::string& message)
    : std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + message),
      file_(file),
      line_(line) {}

namespace {

// A YAML node as the world parser sees it: plain values with their lines.
struct YamlNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  int line = 1;                 // 1-based line of the node's first character
  size_t offset = 0;            // byte offset of that character in the text
  std::string scalar;           // kScalar: the value
  bool plain = false;           // kScalar: unquoted, untagged (numbers and booleans must be)
  std::vector<YamlNode> items;  // kSequence: the items; kMap: key, value, key, value, ...

  // The first key node equal to `key` in a mapping, or nullptr.
  const YamlNode* FindKey(std::string_view key) const {
    for (size_t k = 0; k + 1 < items.size(); k += 2) {
      if (items[k].scalar == key) return &items[k];
    }
    return nullptr;
  }
  // The value of that entry, or nullptr.
  const YamlNode* Find(std::string_view key) const {
    const YamlNode* found = FindKey(key);
    return found ? found + 1 : nullptr;
  }
};

// Line (1-based) of byte `offset` of `text`.
int LineOf(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

// Builds the YamlNode tree of one document from yaml-cpp's parser events and
// refuses what a world file has no use for: aliases and anchors, tags, keys
// that are not scalars, nesting deeper than limits::kNesting, a second document.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(const std::filesystem::path& file, std::string_view text)
      : file_(file), text_(text) {}

  // The document's root; nullopt for a stream without a document.
  std::optional<YamlNode>& root() { return root_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ > 0) {
      Fail(mark, "a world file holds one YAML document; a second one starts here");
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    YamlNode node = Start(mark, "", anchor, YamlNode::Kind::kNull);
    // yaml-cpp marks an empty value at the next token: go back over the
    // white space to the line of the `key:` or `-` that introduced it.
    const size_t next = std::min(node.offset, text_.size());
    size_t k = next;
    while (k > 0 && std::isspace(static_cast<unsigned char>(text_[k - 1]))) --k;
    node.line = std::max(
        1, node.line - static_cast<int>(std::count(text_.begin() + k, text_.begin() + next, '\n')));
    Add(std::move(node));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "YAML aliases (*name) are not supported in world files; write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    YamlNode node = Start(mark, tag, anchor, YamlNode::Kind::kScalar);
    node.plain = tag == "?";
    node.scalar = value;
    if (node.plain && (value == "~" || value == "null" || value == "Null" || value == "NULL")) {
      node.kind = YamlNode::Kind::kNull;
    }
    Add(std::move(node));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(Start(mark, tag, anchor, YamlNode::Kind::kSequence));
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(Start(mark, tag, anchor, YamlNode::Kind::kMap));
  }
  void OnMapEnd() override { Close(); }

 private:
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const {
    throw WorldError(file_, std::max(1, mark.line + 1), message);
  }

  // A node at `mark`; tags other than the non-specific ones (none, `!`) and
  // anchors are refused.
  YamlNode Start(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                 YamlNode::Kind kind) const {
    if (anchor != YAML::NullAnchor) {
      Fail(mark, "YAML anchors (&name) are not supported in world files");
    }
    if (!tag.empty() && tag != "?" && tag != "!") {
      Fail(mark, "YAML tags (" + Quoted(tag) + ") are not supported in world files");
    }
    YamlNode node;
    node.kind = kind;
    node.line = std::max(1, mark.line + 1);
    node.offset = static_cast<size_t>(std::max(0, mark.pos));
    return node;
  }

  void Open(YamlNode node) {
    if (open_.size() >= static_cast<size_t>(limits::kNesting)) {
      throw WorldError(file_, node.line,
                       "nested deeper than " + std::to_string(limits::kNesting) + " levels");
    }
    open_.push_back(std::move(node));
  }
  void Close() {
    YamlNode node = std::move(open_.back());
    open_.pop_back();
    Add(std::move(node));
  }
  void Add(YamlNode node) {
    if (open_.empty()) {
      root_ = std::move(node);
      return;
    }
    YamlNode& parent = open_.back();
    const bool is_key = parent.kind == YamlNode::Kind::kMap && parent.items.size() % 2 == 0;
    if (is_key && node.kind != YamlNode::Kind::kScalar) {
      throw WorldError(file_, node.line, "mapping keys must be names");
    }
    parent.items.push_back(std::move(node));
  }

  const std::filesystem::path& file_;
  std::string_view text_;
  int documents_ = 0;
  std::vector<YamlNode> open_;  // the collections being built, innermost last
  std::optional<YamlNode> root_;
};

std::string ListOf(const std::set<std::string>& names) {
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

class Parser {
 public:
  explicit Parser(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YamlNode& node, const std::string& message) const {
    throw WorldError(file_, node.line, message);
  }
  [[noreturn]] void FailAt(int line, const std::string& message) const {
    throw WorldError(file_, line, message);
  }

  // A mapping whose keys are all in `allowed`, each at most once.
  void ExpectMap(const YamlNode& node, const std::string& what,
                 const std::set<std::string>& allowed) const {
    if (node.kind != YamlNode::Kind::kMap) Fail(node, what + " must be a mapping");
    std::map<std::string_view, int> seen;  // key -> line
    for (size_t k = 0; k < node.items.size(); k += 2) {
      const YamlNode& key = node.items[k];
      if (!allowed.count(key.scalar)) {
        Fail(key, "unknown key " + Quoted(key.scalar) + " in " + what +
                      " (allowed: " + ListOf(allowed) + ")");
      }
      const auto [first, inserted] = seen.emplace(key.scalar, key.line);
      if (!inserted) {
        Fail(key, "duplicate key " + Quoted(key.scalar) + " in " + what + " (first on line " +
                      std::to_string(first->second) + ")");
      }
    }
  }

  const std::string& Scalar(const YamlNode& node, const std::string& what) const {
    if (node.kind == YamlNode::Kind::kNull) Fail(node, what + " has no value");
    if (node.kind != YamlNode::Kind::kScalar) Fail(node, what + " must be a single value");
    return node.scalar;
  }
  // The text of a number or a boolean: a plain scalar.
  const std::string& Literal(const YamlNode& node, const std::string& what) const {
    const std::string& text = Scalar(node, what);
    if (!node.plain) Fail(node, what + " is a quoted string; write the value without quotes");
    return text;
  }

  template <typename T>
  T Integer(const YamlNode& node, const std::string& what, T min, T max) const {
    std::string error;
    const auto value = ParseInteger(Literal(node, what), static_cast<std::uint64_t>(min),
                                    static_cast<std::uint64_t>(max), error);
    if (!value) Fail(node, what + " " + error);
    return static_cast<T>(*value);
  }
  double Real(const YamlNode& node, const std::string& what, double min, double max) const {
    std::string error;
    const auto value = ParseReal(Literal(node, what), min, max, error);
    if (!value) Fail(node, what + " " + error);
    return *value;
  }
  double Probability(const YamlNode& node, const std::string& what) const {
    std::string error;
    const auto value = ParseReal(Literal(node, what), 0.0, 1.0, error);
    if (!value) Fail(node, what + " must be a probability in [0, 1]");
    return *value;
  }
  double Weight(const YamlNode& node, const std::string& what) const {
    return Real(node, what, limits::kMinWeight, limits::kMaxWeight);
  }
  double LengthCap(const YamlNode& node, const std::string& what) const {
    return Real(node, what, 1.0, limits::kMaxLength);
  }
  bool Boolean(const YamlNode& node, const std::string& what) const {
    const std::string& text = Literal(node, what);
    static const std::set<std::string> kTrue = {"true", "True", "TRUE", "yes", "Yes", "YES"};
    static const std::set<std::string> kFalse = {"false", "False", "FALSE", "no", "No", "NO"};
    if (kTrue.count(text)) return true;
    if (kFalse.count(text)) return false;
    Fail(node, what + " must be true or false, not " + Quoted(text));
  }
  // Free text: UTF-8 without control characters (tab and newline allowed when
  // `multiline`), so that it can go into the report as it is.
  std::string Text(const YamlNode& node, const std::string& what, bool multiline) const {
    const std::string& text = Scalar(node, what);
    const size_t invalid = FindInvalidUtf8(text);
    if (invalid != std::string::npos) Fail(node, what + " is not UTF-8 text");
    const size_t control = FindControlCharacter(text, multiline);
    if (control != std::string::npos) {
      Fail(node, what + " contains the control character " + CodePointAt(text, control));
    }
    return text;
  }
  template <typename Enum, std::size_t N>
  Enum OneOf(const YamlNode& node, const std::string& what,
             const std::array<SettingName<Enum>, N>& names) const {
    const std::string& v = Scalar(node, what);
    if (const auto value = FindSetting(names, v)) return *value;
    const std::vector<std::string> list = SettingNames(names);
    Fail(node, what + " must be one of " + ListOf(std::set<std::string>(list.begin(), list.end())) +
                   ", not " + Quoted(v));
  }

  // The S<k> and G<k> markers of a layout, by agent k.
  struct Markers {
    std::map<int, std::pair<int, int>> starts, goals;  // agent -> (row, col)
    std::map<int, int> start_lines, goal_lines;
  };
  // The terrain of one layout token (`.`, `M`, `W`), or `.` for a cell of
  // markers (e.g. S2G1), which are recorded for their agents at (row, col).
  char LayoutCell(const std::string& token, int line, int row, int col, Markers& markers) const {
    if (token == "M" || token == "W" || token == ".") return token[0];
    size_t k = 0;
    while (k < token.size()) {
      const char kind = token[k];
      size_t end = k + 1;
      while (end < token.size() && std::isdigit(static_cast<unsigned char>(token[end]))) ++end;
      if ((kind != 'S' && kind != 'G') || end == k + 1) {
        FailAt(line, "grid.layout: unknown cell " + Quoted(token) +
                         " (use `.`, `M`, `W`, or markers like S1, G2, S2G1)");
      }
      int agent = 0;
      const auto [last, error] = std::from_chars(token.data() + k + 1, token.data() + end, agent);
      if (error != std::errc() || last != token.data() + end || agent < 1 ||
          agent > limits::kAgents) {
        FailAt(line, "grid.layout: agents are numbered 1 to " + std::to_string(limits::kAgents) +
                         ", not " + Quoted(token.substr(k, end - k)));
      }
      auto& where = kind == 'S' ? markers.starts : markers.goals;
      auto& lines = kind == 'S' ? markers.start_lines : markers.goal_lines;
      if (where.count(agent)) {
        FailAt(line, "grid.layout: agent " + std::to_string(agent) + " has two " +
                         (kind == 'S' ? "starts" : "goals") + " (the other on line " +
                         std::to_string(lines[agent]) + ")");
      }
      where[agent] = {row, col};
      lines[agent] = line;
      k = end;
    }
    return '.';
  }

  void ParseLayout(const YamlNode& node, GridSpec& grid) const {
    // Only a literal block keeps the rows apart (a folded or plain scalar
    // joins them into one); its text starts on the line after the `|`.
    if (node.kind != YamlNode::Kind::kScalar || node.offset >= text_.size() ||
        text_[node.offset] != '|') {
      Fail(node, "grid.layout must be a block of text rows (use `layout: |`)");
    }
    grid.layout_line = node.line + 1;
    std::istringstream text(node.scalar);
    std::string row_text;
    Markers markers;
    int row = 0;
    // Every text line is a line of the file, blank ones included.
    for (int line = grid.layout_line; std::getline(text, row_text); ++line) {
      std::istringstream tokens(row_text);
      std::string token;
      int col = 0;
      while (tokens >> token) {
        grid.terrain.push_back(LayoutCell(token, line, row, col, markers));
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
    const int agents = std::max(markers.starts.empty() ? 0 : markers.starts.rbegin()->first,
                                markers.goals.empty() ? 0 : markers.goals.rbegin()->first);
    for (int a = 1; a <= agents; ++a) {
      const std::string who = "grid.layout: agent " + std::to_string(a);
      if (!markers.starts.count(a)) Fail(node, who + " has no start S" + std::to_string(a));
      if (!markers.goals.count(a)) Fail(node, who + " has no goal G" + std::to_string(a));
      GridAgentSpec spec;
      spec.start_row = markers.starts[a].first;
      spec.start_col = markers.starts[a].second;
      spec.goal_row = markers.goals[a].first;
      spec.goal_col = markers.goals[a].second;
      spec.start_line = markers.start_lines[a];
      spec.goal_line = markers.goal_lines[a];
      grid.agents.push_back(spec);
    }
  }

  // grid.agents: [{start: [row, col], goal: [row, col]}, ...] instead of the
  // layout's S/G markers (useful when a start and a goal share a cell).
  void ParseAgents(const YamlNode& node, GridSpec& grid) const {
    if (node.kind != YamlNode::Kind::kSequence || node.items.empty()) {
      Fail(node, "grid.agents must be a non-empty list");
    }
    if (node.items.size() > static_cast<size_t>(limits::kAgents)) {
      Fail(node.items[limits::kAgents],
           "grid.agents: at most " + std::to_string(limits::kAgents) + " agents are supported");
    }
    int index = 0;
    for (const YamlNode& item : node.items) {
      ++index;
      const std::string who = "grid.agents[" + std::to_string(index) + "]";
      ExpectMap(item, who, {"start", "goal"});
      GridAgentSpec spec;
      auto cell = [&](const char* key, int& row, int& col, int& line) {
        const YamlNode* at = item.Find(key);
        if (!at) Fail(item, who + ": missing `" + key + "`");
        if (at->kind != YamlNode::Kind::kSequence || at->items.size() != 2) {
          Fail(*at, who + "." + key + " must be [row, col]");
        }
        constexpr int kLargest = std::numeric_limits<int>::max();
        row = Integer(at->items[0], who + "." + key + " row", 0, kLargest);
        col = Integer(at->items[1], who + "." + key + " column", 0, kLargest);
        line = at->line;
        if (row >= grid.rows || col >= grid.cols) {
          Fail(*at, who + "." + key + " [" + std::to_string(row) + ", " + std::to_string(col) +
                        "] is outside the " + std::to_string(grid.rows) + " x " +
                        std::to_string(grid.cols) + " grid");
        }
      };
      cell("start", spec.start_row, spec.start_col, spec.start_line);
      cell("goal", spec.goal_row, spec.goal_col, spec.goal_line);
      grid.agents.push_back(spec);
    }
  }

  void ParseGrid(const YamlNode& key, const YamlNode& grid, WorldSpec& world) const {
    ExpectMap(grid, "grid", {"layout", "slip", "collision", "agents"});
    world.grid.line = key.line;
    const YamlNode* layout = grid.Find("layout");
    if (!layout) Fail(grid, "grid: missing `layout`");
    ParseLayout(*layout, world.grid);
    if (const YamlNode* agents = grid.Find("agents")) {
      if (!world.grid.agents.empty()) {
        Fail(*grid.FindKey("agents"),
             "grid.agents and the S/G markers of grid.layout both place "
             "the agents; keep one of them");
      }
      ParseAgents(*agents, world.grid);
    }
    if (world.grid.agents.empty()) {
      Fail(*layout,
           "grid has no agent (mark starts S1, S2, ... and goals G1, ... in the "
           "layout, or list grid.agents)");
    }
    if (const YamlNode* slip = grid.Find("slip")) {
      world.grid.slip = Probability(*slip, "grid.slip");
      if (world.grid.slip >= 1.0) Fail(*slip, "grid.slip must be below 1");
    }
    if (const YamlNode* collision = grid.Find("collision")) {
      world.grid.collision = OneOf(*collision, "grid.collision", kCollisionNames);
    }
  }

  void ParseSynthesis(const YamlNode& s, SynthesisSpec& out) const {
    ExpectMap(s, "synthesis",
              {"reach_weight", "length_weight", "correlation_weight", "iterations", "max_length",
               "initial_guess", "baseline", "solver", "multistart", "starts", "seed"});
    if (auto* v = s.Find("reach_weight")) out.reach_weight = Weight(*v, "synthesis.reach_weight");
    if (auto* v = s.Find("length_weight"))
      out.length_weight = Weight(*v, "synthesis.length_weight");
    if (auto* v = s.Find("correlation_weight")) {
      out.correlation_weight = Weight(*v, "synthesis.correlation_weight");
    }
    if (auto* v = s.Find("iterations")) {
      out.iterations = Integer(*v, "synthesis.iterations", 0, limits::kIterations);
    }
    if (auto* v = s.Find("max_length")) out.max_length = LengthCap(*v, "synthesis.max_length");
    if (auto* v = s.Find("baseline"))
      out.baseline = OneOf(*v, "synthesis.baseline", kBaselineNames);
    if (auto* v = s.Find("solver")) out.solver = OneOf(*v, "synthesis.solver", kSolverNames);
    if (auto* v = s.Find("multistart")) out.multistart = Boolean(*v, "synthesis.multistart");
    if (auto* v = s.Find("starts"))
      out.starts = Integer(*v, "synthesis.starts", 0, limits::kStarts);
    if (auto* v = s.Find("seed")) {
      out.seed =
          Integer(*v, "synthesis.seed", 0ULL, std::numeric_limits<unsigned long long>::max());
    }
    if (const YamlNode* g = s.Find("initial_guess")) {
      ExpectMap(*g, "synthesis.initial_guess", {"length_weight", "entropy_weight", "max_length"});
      const std::string what = "synthesis.initial_guess.";
      if (auto* v = g->Find("length_weight")) {
        out.initial_length_weight = Weight(*v, what + "length_weight");
      }
      if (auto* v = g->Find("entropy_weight")) {
        out.initial_entropy_weight = Weight(*v, what + "entropy_weight");
      }
      if (auto* v = g->Find("max_length"))
        out.initial_max_length = LengthCap(*v, what + "max_length");
    }
  }

  void ParseEvaluation(const YamlNode& e, EvaluationSpec& out) const {
    ExpectMap(e, "evaluation",
              {"episodes", "max_steps", "seed", "q", "loss_probability", "believed_end"});
    if (auto* v = e.Find("episodes")) {
      out.episodes = Integer(*v, "evaluation.episodes", 1LL, limits::kEpisodes);
    }
    if (auto* v = e.Find("max_steps")) {
      out.max_steps = Integer(*v, "evaluation.max_steps", 1, limits::kMaxSteps);
    }
    if (auto* v = e.Find("seed")) {
      out.seed =
          Integer(*v, "evaluation.seed", 0ULL, std::numeric_limits<unsigned long long>::max());
    }
    if (auto* v = e.Find("loss_probability")) {
      out.loss_probability = Probability(*v, "evaluation.loss_probability");
    }
    if (auto* v = e.Find("believed_end")) {
      out.believed_end = OneOf(*v, "evaluation.believed_end", kBelievedEndNames);
    }
    if (const YamlNode* q = e.Find("q")) {
      if (q->kind != YamlNode::Kind::kSequence || q->items.empty()) {
        Fail(*q, "evaluation.q must be a non-empty list");
      }
      if (q->items.size() > static_cast<size_t>(limits::kQValues)) {
        Fail(q->items[limits::kQValues],
             "evaluation.q has more than " + std::to_string(limits::kQValues) + " values");
      }
      out.q.clear();
      for (const YamlNode& item : q->items)
        out.q.push_back(Probability(item, "evaluation.q entry"));
    }
  }

  // The text as a whole: its size, UTF-8, no control characters.
  void CheckText(std::string_view text) const {
    if (text.size() > limits::kFileBytes) {
      FailAt(1, "world file is larger than " + std::to_string(limits::kFileBytes >> 20) + " MiB");
    }
    const size_t invalid = FindInvalidUtf8(text);
    if (invalid != std::string_view::npos) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[invalid]));
      FailAt(LineOf(text, invalid),
             std::string("world file is not UTF-8 text (byte ") + byte + ")");
    }
    // Carriage returns only as part of CR LF line ends.
    for (size_t from = 0; from < text.size(); ++from) {
      const size_t at = FindControlCharacter(text.substr(from), true);
      if (at == std::string_view::npos) break;
      from += at;
      if (text[from] == '\r' && from + 1 < text.size() && text[from + 1] == '\n') continue;
      FailAt(LineOf(text, from), "world file holds the control character " +
                                     CodePointAt(text, from) + " (world files are plain text)");
    }
  }

  YamlNode ReadTree(std::string_view text) const {
    TreeBuilder builder(file_, text);
    try {
      std::istringstream stream{std::string(text)};
      YAML::Parser parser(stream);
      while (parser.HandleNextDocument(builder)) {
      }
    } catch (const YAML::Exception& e) {
      FailAt(std::max(1, e.mark.line + 1), "YAML syntax error: " + e.msg);
    }
    if (!builder.root() || builder.root()->kind == YamlNode::Kind::kNull) {
      FailAt(1, "world file is empty");
    }
    return std::move(*builder.root());
  }

  WorldSpec Parse(std::string_view text) {
    if (FindInvalidUtf8(file_.string()) != std::string::npos) {
      FailAt(1, "the file name is not UTF-8 (rename the file: the name goes into the report)");
    }
    CheckText(text);
    constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
    if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
      text.remove_prefix(kByteOrderMark.size());  // yaml-cpp's offsets start after it
    }
    text_ = text;
    const YamlNode root = ReadTree(text);
    WorldSpec world;
    world.source = file_;
    ExpectMap(root, "the world", {"name", "description", "grid", "synthesis", "evaluation"});
    if (auto* v = root.Find("name")) world.name = Text(*v, "name", false);
    if (world.name.empty()) world.name = file_.stem().string();
    if (auto* v = root.Find("description")) world.description = Text(*v, "description", true);
    const YamlNode* grid = root.FindKey("grid");
    if (!grid) FailAt(1, "missing `grid:` section");
    ParseGrid(grid[0], grid[1], world);
    if (auto* s = root.Find("synthesis")) ParseSynthesis(*s, world.synthesis);
    if (auto* e = root.Find("evaluation")) ParseEvaluation(*e, world.evaluation);
    return world;
  }

 private:
  std::filesystem::path file_;
  std::string_view text_;  // the document, for the style of block scalars
};

// The bytes of a world file, at most one more than limits::kFileBytes.
std::string ReadWorldFile(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw WorldError(path, 1, "cannot read the world file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WorldError(path, 1, std::string("cannot open the world file: ") + std::strerror(errno));
  }
  std::string text(limits::kFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw WorldError(path, 1, "cannot read the world file");
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

}  // namespace

WorldSpec ParseWorld(std::string_view text, const std::filesystem::path& name) {
  return Parser(name).Parse(text);
}

WorldSpec LoadWorld(const std::filesystem::path& path) {
  return ParseWorld(ReadWorldFile(path), path);
}

}  // namespace hush
