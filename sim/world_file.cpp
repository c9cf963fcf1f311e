#include "sim/world_file.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "sim/limits.h"
#include "sim/setting_names.h"
#include "sim/setting_text.h"
#include "sim/yaml_document.h"

namespace hush {
namespace {

// communication.model; `los` is a synonym of `line_of_sight`, as on the
// command line.
constexpr std::array<SettingName<LinkModel::Kind>, 6> kCommunicationNames{
    {{"full", LinkModel::Kind::kPerfect},
     {"none", LinkModel::Kind::kNever},
     {"bernoulli", LinkModel::Kind::kBernoulli},
     {"loss", LinkModel::Kind::kGeometricLoss},
     {"line_of_sight", LinkModel::Kind::kLineOfSight},
     {"los", LinkModel::Kind::kLineOfSight}}};

// A length or time for a message: up to 6 significant digits.
std::string Metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// The smallest axis-aligned box around a shape.
Box Extent(const Shape& shape) {
  if (const auto* box = std::get_if<Box>(&shape)) return *box;
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    const Vec2 r{circle->radius, circle->radius};
    return {circle->center - r, circle->center + r};
  }
  const auto& vertices = std::get<Polygon>(shape).vertices;
  Box extent{vertices.front(), vertices.front()};
  for (const Vec2& v : vertices) {
    extent.min = {std::min(extent.min.x, v.x), std::min(extent.min.y, v.y)};
    extent.max = {std::max(extent.max.x, v.x), std::max(extent.max.y, v.y)};
  }
  return extent;
}

// Messages name the line, and the column too in the continuous sections
// (the older sections keep "file:line: message", which scripts rely on).
class Parser : public YamlReader {
 public:
  explicit Parser(std::filesystem::path file) : YamlReader(std::move(file)) {}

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
      world.grid.slip = Slip(*slip, "grid.slip");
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

  // --- Continuous worlds (docs/world-format.md).

  // A real in (0, max]: sizes, radii, speeds.
  double Positive(const YamlNode& node, const std::string& what, double max) const {
    std::string error;
    const std::optional<double> value = ParseReal(Literal(node, what), -max, max, error);
    if (value && !(*value > 0.0)) Fail(node, what + " must be > 0, not " + Quoted(node.scalar));
    if (!value) {
      char most[32];
      std::snprintf(most, sizeof most, "%g", max);
      Fail(node,
           what + " must be a number > 0 and at most " + most + ", not " + Quoted(node.scalar));
    }
    return *value;
  }
  // A slip probability: in [0, 1) (a slip of 1 would never move).
  double Slip(const YamlNode& node, const std::string& what) const {
    std::string error;
    const std::optional<double> value = ParseReal(Literal(node, what), 0.0, 1.0, error);
    if (!value || *value >= 1.0) {
      Fail(node, what + " must be a probability below 1, in [0, 1), not " + Quoted(node.scalar));
    }
    return *value;
  }
  // A node that must be there: `key` of mapping `map`.
  const YamlNode& Required(const YamlNode& map, const char* key, const std::string& what) const {
    const YamlNode* value = map.Find(key);
    if (!value) Fail(map, what + ": missing `" + key + "`");
    return *value;
  }
  Vec2 Point(const YamlNode& node, const std::string& what) const {
    if (node.kind != YamlNode::Kind::kSequence || node.items.size() != 2) {
      Fail(node, what + " must be a point [x, y] in metres");
    }
    return {Real(node.items[0], what + " x", -limits::kCoordinate, limits::kCoordinate),
            Real(node.items[1], what + " y", -limits::kCoordinate, limits::kCoordinate)};
  }
  Box BoxOf(const YamlNode& node, const std::string& what) const {
    ExpectMap(node, what, {"min", "max"});
    const Box box{Point(Required(node, "min", what), what + ".min"),
                  Point(Required(node, "max", what), what + ".max")};
    if (const auto reason = ValidateBox(box)) {
      Fail(node, what + ": " + *reason + " (min is the lower-left corner, max the upper-right)");
    }
    return box;
  }
  Circle CircleOf(const YamlNode& node, const std::string& what) const {
    ExpectMap(node, what, {"center", "radius"});
    return {Point(Required(node, "center", what), what + ".center"),
            Positive(Required(node, "radius", what), what + ".radius", limits::kCoordinate)};
  }
  Polygon PolygonOf(const YamlNode& node, const std::string& what) const {
    if (node.kind != YamlNode::Kind::kSequence) {
      Fail(node, what + " must be a list of vertices [[x, y], ...]");
    }
    if (node.items.size() < 3) {
      Fail(node, what + " has " + std::to_string(node.items.size()) +
                     " vertices; a polygon needs at least 3");
    }
    if (node.items.size() > static_cast<size_t>(limits::kPolygonVertices)) {
      Fail(node, what + " has more than " + std::to_string(limits::kPolygonVertices) +
                     " vertices (split it into several polygons)");
    }
    Polygon polygon;
    for (size_t k = 0; k < node.items.size(); ++k) {
      polygon.vertices.push_back(Point(node.items[k], what + "[" + std::to_string(k) + "]"));
    }
    if (const auto reason = ValidatePolygon(polygon)) {
      Fail(node, what + ": " + *reason +
                     " (list the vertices in order around a simple polygon, without holes)");
    }
    return polygon;
  }
  // The one shape key of `item` among `keys` (polygon, box, circle).
  Shape ShapeOf(const YamlNode& item, const std::string& what,
                const std::vector<std::string>& keys) const {
    const YamlNode* found = nullptr;
    std::string key;
    for (const std::string& k : keys) {
      if (const YamlNode* value = item.Find(k)) {
        if (found) Fail(*item.FindKey(k), what + " has both `" + key + "` and `" + k + "`");
        found = value;
        key = k;
      }
    }
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "`" : " or `") + k + "`";
    if (!found) Fail(item, what + ": missing the shape (" + list + ")");
    if (key == "polygon") return PolygonOf(*found, what + ".polygon");
    if (key == "box") return BoxOf(*found, what + ".box");
    return CircleOf(*found, what + ".circle");
  }
  void CheckInBounds(const Shape& shape, const Box& bounds, const YamlNode& node,
                     const std::string& what) const {
    const Box extent = Extent(shape);
    if (extent.min.x < bounds.min.x || extent.min.y < bounds.min.y || extent.max.x > bounds.max.x ||
        extent.max.y > bounds.max.y) {
      Fail(node, what + " reaches outside the bounds [" + Metres(bounds.min.x) + ", " +
                     Metres(bounds.max.x) + "] x [" + Metres(bounds.min.y) + ", " +
                     Metres(bounds.max.y) + "] m (move it inside or widen `bounds`)");
    }
  }

  Box ParseBounds(const YamlNode& node) const { return BoxOf(node, "bounds"); }

  void ParseTerrain(const YamlNode& node, ContinuousSpec& world) const {
    if (node.kind != YamlNode::Kind::kSequence) Fail(node, "terrain must be a list");
    if (node.items.size() > static_cast<size_t>(limits::kTerrainItems)) {
      Fail(node, "terrain has more than " + std::to_string(limits::kTerrainItems) + " items");
    }
    for (size_t k = 0; k < node.items.size(); ++k) {
      const YamlNode& item = node.items[k];
      const std::string what = "terrain[" + std::to_string(k) + "]";
      ExpectMap(item, what, {"kind", "polygon", "box", "circle"});
      TerrainSpec terrain;
      terrain.kind = OneOf(Required(item, "kind", what), what + ".kind", kTerrainKindNames);
      terrain.shape = ShapeOf(item, what, {"polygon", "box", "circle"});
      CheckInBounds(terrain.shape, world.physics.bounds, item, what);
      world.physics.terrain.push_back(std::move(terrain));
    }
  }

  void ParseDisturbances(const YamlNode& node, DisturbanceOptions& out) const {
    ExpectMap(node, "physics.disturbances",
              {"velocity_noise", "slip_probability", "slip_distance", "slip_directions",
               "push_probability", "push_speed"});
    const std::string what = "physics.disturbances.";
    constexpr double kSpeed = 100.0;  // m/s
    if (auto* v = node.Find("velocity_noise")) {
      out.velocity_noise = Real(*v, what + "velocity_noise", 0.0, kSpeed);
    }
    if (auto* v = node.Find("slip_probability")) {
      out.slip_probability = Probability(*v, what + "slip_probability");
    }
    if (auto* v = node.Find("slip_distance")) {
      out.slip_distance = Real(*v, what + "slip_distance", 0.0, limits::kCoordinate);
    }
    if (auto* v = node.Find("slip_directions")) {
      out.slip_directions = Integer(*v, what + "slip_directions", 0, 360);
    }
    if (auto* v = node.Find("push_probability")) {
      out.push_probability = Probability(*v, what + "push_probability");
    }
    if (auto* v = node.Find("push_speed"))
      out.push_speed = Real(*v, what + "push_speed", 0, kSpeed);
  }

  void ParsePhysics(const YamlNode& node, ContinuousSpec& world) const {
    ExpectMap(node, "physics", {"rate", "epoch", "min_separation", "seed", "disturbances"});
    PhysicsSpec& physics = world.physics;
    if (auto* v = node.Find("rate")) physics.rate = Real(*v, "physics.rate", 1.0, limits::kRate);
    if (auto* v = node.Find("epoch")) {
      world.epoch = Positive(*v, "physics.epoch", limits::kEpoch);
      if (world.epoch * physics.rate < 1.0) {
        Fail(*v, "physics.epoch " + Metres(world.epoch) + " s is shorter than one physics step (" +
                     "1 / rate = " + Metres(1.0 / physics.rate) + " s)");
      }
    }
    if (auto* v = node.Find("min_separation")) {
      physics.min_separation = Real(*v, "physics.min_separation", 0.0, 100.0);
    }
    if (auto* v = node.Find("seed")) {
      world.seed =
          Integer(*v, "physics.seed", 0ULL, std::numeric_limits<unsigned long long>::max());
    }
    if (auto* v = node.Find("disturbances")) {
      ParseDisturbances(*v, physics.disturbances);
      world.own_slip = v->Find("slip_probability") != nullptr;
    }
  }

  // Number of cells of `size` along `extent`, which must be a whole number.
  int CellCount(const YamlNode& node, double extent, double size, const char* axis,
                bool given) const {
    const double count = std::round(extent / size);
    if (std::abs(count * size - extent) > 1e-9 * std::max(1.0, extent) || count < 1.0 ||
        count > limits::kCells) {
      Fail(node, std::string(given ? "" : "the default ") + "abstraction.cell_size " +
                     Metres(size) + " m does not divide the " + axis + " of the bounds (" +
                     Metres(extent) + " m) into 1 to " + std::to_string(limits::kCells) +
                     " whole cells (or give rows and cols)");
    }
    return static_cast<int>(count);
  }
  void ParseCells(const YamlNode& node, ContinuousSpec& world) const {
    AbstractionSpec& out = world.abstraction;
    const Box& b = world.physics.bounds;
    const Vec2 extent = b.max - b.min;
    const YamlNode* size = node.Find("cell_size");
    const YamlNode* rows = node.Find("rows");
    const YamlNode* cols = node.Find("cols");
    if (size && (rows || cols)) {
      Fail(*node.FindKey(rows ? "rows" : "cols"),
           "abstraction: give cell_size or rows and cols, not both");
    }
    if (rows || cols) {
      out.rows =
          Integer(Required(node, "rows", "abstraction"), "abstraction.rows", 1, limits::kCells);
      out.cols =
          Integer(Required(node, "cols", "abstraction"), "abstraction.cols", 1, limits::kCells);
      out.cell = {extent.x / out.cols, extent.y / out.rows};
      CheckGridCells(*node.FindKey("rows"), "abstraction.rows and cols", out);
      return;
    }
    const double cell = size ? Positive(*size, "abstraction.cell_size", limits::kCoordinate) : 1.0;
    const YamlNode& at = size ? *size : node;
    out.cols = CellCount(at, extent.x, cell, "width", size != nullptr);
    out.rows = CellCount(at, extent.y, cell, "height", size != nullptr);
    out.cell = {cell, cell};
    CheckGridCells(
        at,
        std::string(size ? "" : "the default ") + "abstraction.cell_size " + Metres(cell) + " m",
        out);
  }
  // Refuses a grid of more than limits::kGridCells cells, before any is built.
  void CheckGridCells(const YamlNode& node, const std::string& what,
                      const AbstractionSpec& grid) const {
    const long long cells = static_cast<long long>(grid.rows) * grid.cols;
    if (cells <= limits::kGridCells) return;
    Fail(node, what + " makes a grid of " + std::to_string(grid.rows) + " x " +
                   std::to_string(grid.cols) + " = " + std::to_string(cells) + " cells; at most " +
                   std::to_string(limits::kGridCells) + " are supported (use larger cells)");
  }

  // Without the section, the default 1 m cells must still tile the bounds;
  // a misfit is then reported at `bounds`.
  void ParseAbstraction(const YamlNode* node, const YamlNode& bounds, ContinuousSpec& world) const {
    YamlNode empty;
    empty.kind = YamlNode::Kind::kMap;
    empty.line = bounds.line;
    empty.column = bounds.column;
    const YamlNode& a = node ? *node : empty;
    ExpectMap(
        a, "abstraction",
        {"cell_size", "rows", "cols", "coverage_threshold", "collision", "slip", "calibrate"});
    ParseCells(a, world);
    AbstractionSpec& out = world.abstraction;
    if (auto* v = a.Find("coverage_threshold")) {
      out.coverage_threshold = Positive(*v, "abstraction.coverage_threshold", 1.0);
    }
    if (auto* v = a.Find("collision")) {
      out.collision = OneOf(*v, "abstraction.collision", kAbstractionCollisionNames);
    }
    if (a.Find("slip") && a.Find("calibrate")) {
      Fail(*a.FindKey("calibrate"), "abstraction: give slip or calibrate, not both");
    }
    if (auto* v = a.Find("slip")) {
      out.slip = Slip(*v, "abstraction.slip");
    }
    if (auto* c = a.Find("calibrate")) out.calibrate = ParseCalibration(*c);
  }
  CalibrationSetting ParseCalibration(const YamlNode& node) const {
    ExpectMap(node, "abstraction.calibrate", {"samples", "seed"});
    CalibrationSetting calibration;
    if (auto* v = node.Find("samples")) {
      calibration.samples =
          Integer(*v, "abstraction.calibrate.samples", 1, limits::kCalibrationSamples);
    }
    if (auto* v = node.Find("seed")) {
      calibration.seed = Integer(*v, "abstraction.calibrate.seed", 0ULL,
                                 std::numeric_limits<unsigned long long>::max());
    }
    return calibration;
  }

  // `communication:` as one spelling (`los:4`, as --comm), or as a mapping
  // {model, q, p, range} whose model is a name (its parameter from its own
  // key or the default) or a spelling.
  LinkModel ParseCommunication(const YamlNode& node) const {
    if (node.kind == YamlNode::Kind::kScalar) return Link(node, "communication");
    ExpectMap(node, "communication", {"model", "q", "p", "range"});
    const YamlNode* model = node.Find("model");
    if (!model) return LinkParameters(node, LinkModel::Perfect(), false);
    if (Scalar(*model, "communication.model").find(':') != std::string::npos) {
      return LinkParameters(node, Link(*model, "communication.model"), true);
    }
    const LinkModel::Kind kind = OneOf(*model, "communication.model", kCommunicationNames);
    return LinkParameters(node, DefaultLink(kind), false);
  }

  // `link` with the section's q, p or range; each belongs to one model, and
  // is not given again when the model was `spelled` with its parameter.
  LinkModel LinkParameters(const YamlNode& node, LinkModel link, bool spelled) const {
    const std::array<std::pair<const char*, LinkModel::Kind>, 3> kOwners{
        {{"q", LinkModel::Kind::kBernoulli},
         {"p", LinkModel::Kind::kGeometricLoss},
         {"range", LinkModel::Kind::kLineOfSight}}};
    for (const auto& [key, kind] : kOwners) {
      if (!node.Find(key)) continue;
      const YamlNode& at = *node.FindKey(key);
      if (link.kind != kind) {
        Fail(at, std::string("communication.") + key + " applies to model " +
                     std::string(SettingNameOf(kCommunicationNames, kind)) + " only");
      }
      if (spelled) Fail(at, std::string("communication.") + key + " is given by the model already");
    }
    if (auto* v = node.Find("q")) link.probability = Probability(*v, "communication.q");
    if (auto* v = node.Find("p")) link.probability = Probability(*v, "communication.p");
    if (auto* v = node.Find("range")) {
      link.range = Positive(*v, "communication.range", kMaxLineOfSightRange);
    }
    return link;
  }

  // The model of a name, with the file's default parameter.
  static LinkModel DefaultLink(LinkModel::Kind kind) {
    switch (kind) {
      case LinkModel::Kind::kBernoulli:
        return LinkModel::Bernoulli(kDefaultWorldBernoulliQ);
      case LinkModel::Kind::kGeometricLoss:
        return LinkModel::GeometricLoss(kDefaultWorldLossP);
      case LinkModel::Kind::kLineOfSight:
        return LinkModel::LineOfSight(kDefaultLineOfSightRange);
      case LinkModel::Kind::kNever:
        return LinkModel::Never();
      case LinkModel::Kind::kPerfect:
        break;
    }
    return LinkModel::Perfect();
  }

  // One robot, checked against the bounds, the terrain and the cells.
  void ParseRobot(const YamlNode& item, const std::string& what, ContinuousSpec& world) const {
    ExpectMap(item, what, {"name", "radius", "start", "goal", "max_speed", "max_acceleration"});
    RobotSpec robot;
    robot.name = Text(Required(item, "name", what), what + ".name", false);
    if (robot.name.empty()) Fail(item, what + ".name is empty");
    const YamlNode* radius = item.Find("radius");
    if (radius) robot.radius = Positive(*radius, what + ".radius", limits::kCoordinate);
    const YamlNode& start = Required(item, "start", what);
    robot.start = Point(start, what + ".start");
    constexpr double kLimit = 1000.0;  // m/s and m/s^2
    const YamlNode* speed = item.Find("max_speed");
    if (speed) robot.limits.max_speed = Positive(*speed, what + ".max_speed", kLimit);
    if (auto* v = item.Find("max_acceleration")) {
      robot.limits.max_acceleration = Positive(*v, what + ".max_acceleration", kLimit);
    }
    const YamlNode& goal = Required(item, "goal", what);
    ExpectMap(goal, what + ".goal", {"box", "circle"});
    const Shape region = ShapeOf(goal, what + ".goal", {"box", "circle"});
    CheckRobotSize(robot, world, radius ? *radius : item, speed ? *speed : item, what);
    CheckStart(robot, world, start, what);
    CheckGoal(region, world, goal, what);
    world.physics.robots.push_back(std::move(robot));
    world.goals.push_back(region);
    world.robot_marks.push_back({item.line, item.column});
  }
  void CheckRobotSize(const RobotSpec& robot, const ContinuousSpec& world, const YamlNode& radius,
                      const YamlNode& speed, const std::string& what) const {
    const Vec2 cell = world.abstraction.cell;
    if (2.0 * robot.radius > std::min(cell.x, cell.y)) {
      Fail(radius, what + " is " + Metres(2.0 * robot.radius) +
                       " m across, larger than a cell of the abstraction (" + Metres(cell.x) +
                       " x " + Metres(cell.y) + " m); use a smaller radius or larger cells");
    }
    const double step = robot.limits.max_speed / world.physics.rate;
    constexpr double kLongestStep = 2.0;  // m, Box2D's largest translation per step
    if (!(step < kLongestStep)) {
      Fail(speed, what + ": max_speed / physics.rate = " + Metres(step) +
                      " m per step; Box2D moves a body less than 2 m per step; lower max_speed "
                      "or raise the rate");
    }
    if (!(step < robot.radius)) {
      Fail(speed, what + ": max_speed / physics.rate = " + Metres(step) +
                      " m per step is not below the radius " + Metres(robot.radius) +
                      " m (a step may not jump a robot's size); lower max_speed or raise the rate");
    }
  }
  void CheckStart(const RobotSpec& robot, const ContinuousSpec& world, const YamlNode& start,
                  const std::string& what) const {
    const Circle disc{robot.start, robot.radius};
    CheckInBounds(disc, world.physics.bounds, start, what + " (its disc at the start)");
    const auto& terrain = world.physics.terrain;
    for (size_t t = 0; t < terrain.size(); ++t) {
      if (Contains(terrain[t].shape, robot.start) ||
          BoundaryDistance(terrain[t].shape, robot.start) < robot.radius) {
        const bool water = terrain[t].kind == TerrainKind::kWater;
        Fail(start, what + " starts on terrain[" + std::to_string(t) + "] (" +
                        (water ? "water" : "a mountain") +
                        "); its disc must start clear of mountains and water");
      }
    }
    const auto& robots = world.physics.robots;
    for (size_t r = 0; r < robots.size(); ++r) {
      if (Distance(robot.start, robots[r].start) < robot.radius + robots[r].radius) {
        Fail(start, what + " overlaps robot " + Quoted(robots[r].name) +
                        " at the start (their discs intersect); move them apart");
      }
    }
  }
  void CheckGoal(const Shape& region, const ContinuousSpec& world, const YamlNode& goal,
                 const std::string& what) const {
    CheckInBounds(region, world.physics.bounds, goal, what + ".goal");
    const Box extent = Extent(region);
    const Vec2 centre = 0.5 * (extent.min + extent.max);
    for (size_t t = 0; t < world.physics.terrain.size(); ++t) {
      const TerrainSpec& terrain = world.physics.terrain[t];
      if (terrain.kind == TerrainKind::kMountain && Contains(terrain.shape, centre)) {
        Fail(goal, what + ".goal has its centre inside the mountain terrain[" + std::to_string(t) +
                       "]; put the goal where the robot can stand");
      }
    }
  }

  void ParseRobots(const YamlNode& node, ContinuousSpec& world) const {
    if (node.kind != YamlNode::Kind::kSequence || node.items.empty()) {
      Fail(node, "robots must be a non-empty list");
    }
    if (node.items.size() > static_cast<size_t>(limits::kAgents)) {
      Fail(node.items[limits::kAgents],
           "robots: at most " + std::to_string(limits::kAgents) + " robots are supported");
    }
    for (size_t k = 0; k < node.items.size(); ++k) {
      const std::string what = "robots[" + std::to_string(k) + "]";
      ParseRobot(node.items[k], what, world);
      const auto& robots = world.physics.robots;
      for (size_t r = 0; r + 1 < robots.size(); ++r) {
        if (robots[r].name == robots.back().name) {
          Fail(*node.items[k].Find("name"), what + ".name " + Quoted(robots.back().name) +
                                                " is already the name of robots[" +
                                                std::to_string(r) + "]");
        }
      }
    }
  }

  // The continuous sections; bounds and robots are required, the rest optional.
  ContinuousSpec ParseContinuous(const YamlNode& root) const {
    ContinuousSpec world;
    world.physics.min_separation = kDefaultMinSeparation;
    const YamlNode& bounds = Required(root, "bounds", "a continuous world");
    world.physics.bounds = ParseBounds(bounds);
    if (auto* v = root.Find("terrain")) ParseTerrain(*v, world);
    if (auto* v = root.Find("physics")) ParsePhysics(*v, world);
    ParseAbstraction(root.Find("abstraction"), bounds, world);
    if (auto* v = root.Find("communication")) world.communication = ParseCommunication(*v);
    const YamlNode* robots = root.FindKey("robots");
    if (!robots) Fail(root, "a continuous world: missing `robots`");
    world.line = robots->line;
    ParseRobots(robots[1], world);
    return world;
  }

  WorldSpec Parse(std::string_view text) {
    if (FindInvalidUtf8(file_.string()) != std::string::npos) {
      FailAt(WorldError::kWholeFile,
             "the file name is not UTF-8 (rename the file: the name goes into the report)");
    }
    const YamlNode root = ReadYamlDocument(text, file_, "world file");
    text_ = WithoutByteOrderMark(text);  // yaml-cpp's offsets start after it
    WorldSpec world;
    world.source = file_;
    ExpectMap(root, "the world",
              {"name", "description", "grid", "synthesis", "evaluation", "bounds", "terrain",
               "robots", "physics", "abstraction", "communication"});
    if (auto* v = root.Find("name")) world.name = Text(*v, "name", false);
    if (world.name.empty()) world.name = file_.stem().string();
    if (auto* v = root.Find("description")) world.description = Text(*v, "description", true);
    const YamlNode* grid = root.FindKey("grid");
    const YamlNode* continuous = FirstContinuousKey(root);
    if (grid && continuous) {
      FailAt(continuous->line, "`" + continuous->scalar +
                                   ":` belongs to a continuous world, but this world has a "
                                   "`grid:` (line " +
                                   std::to_string(grid->line) + "); keep one of the two forms");
    }
    if (!grid && !continuous) FailAt(1, "missing `grid:` section (or the continuous `bounds:`)");
    if (grid) ParseGrid(grid[0], grid[1], world);
    if (auto* s = root.Find("synthesis")) ParseSynthesis(*s, world.synthesis);
    if (auto* e = root.Find("evaluation")) ParseEvaluation(*e, world.evaluation);
    columns_ = true;
    if (continuous) world.continuous = ParseContinuous(root);
    return world;
  }

  // The first key of a continuous section in the world, or nullptr.
  static const YamlNode* FirstContinuousKey(const YamlNode& root) {
    for (size_t k = 0; k < root.items.size(); k += 2) {
      static const std::set<std::string> kContinuous = {"bounds",  "terrain",     "robots",
                                                        "physics", "abstraction", "communication"};
      if (kContinuous.count(root.items[k].scalar)) return &root.items[k];
    }
    return nullptr;
  }

 private:
  std::string_view text_;  // the document, for the style of block scalars
};

}  // namespace

WorldSpec ParseWorld(std::string_view text, const std::filesystem::path& name) {
  return Parser(name).Parse(text);
}

WorldSpec LoadWorld(const std::filesystem::path& path) {
  return ParseWorld(ReadInputFile(path, "world file"), path);
}

namespace {

// The 1 m box of grid cell (row, col) of a grid with `rows` rows, row 0 at the top.
Box CellBox(int rows, int row, int col) {
  const double top = rows - row;
  return {{static_cast<double>(col), top - 1.0}, {col + 1.0, top}};
}

Vec2 Centre(const Box& box) { return 0.5 * (box.min + box.max); }

}  // namespace

ContinuousSpec ExpandGridShorthand(const GridSpec& grid) {
  ContinuousSpec world;
  world.physics.bounds = {{0.0, 0.0},
                          {static_cast<double>(grid.cols), static_cast<double>(grid.rows)}};
  world.physics.min_separation = kDefaultMinSeparation;
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const char cell = grid.terrain[static_cast<size_t>(row * grid.cols + col)];
      if (cell == '.') continue;
      const TerrainKind kind = cell == 'M' ? TerrainKind::kMountain : TerrainKind::kWater;
      world.physics.terrain.push_back({kind, CellBox(grid.rows, row, col)});
    }
  }
  for (size_t a = 0; a < grid.agents.size(); ++a) {
    const GridAgentSpec& agent = grid.agents[a];
    RobotSpec robot;
    robot.name = "robot" + std::to_string(a + 1);
    robot.radius = kGridRobotRadius;
    robot.start = Centre(CellBox(grid.rows, agent.start_row, agent.start_col));
    world.physics.robots.push_back(robot);
    world.goals.push_back(CellBox(grid.rows, agent.goal_row, agent.goal_col));
    world.robot_marks.push_back({agent.start_line, 0});
  }
  AbstractionSpec& cells = world.abstraction;
  cells.rows = grid.rows;
  cells.cols = grid.cols;
  cells.slip = grid.slip;
  cells.collision = ToAbstractionCollision(grid.collision);
  return world;
}

AbstractionCollisionSetting ToAbstractionCollision(CollisionSetting grid) {
  switch (grid) {
    case CollisionSetting::kSameCell:
      return AbstractionCollisionSetting::kSameCell;
    case CollisionSetting::kSameCellOrSwap:
      return AbstractionCollisionSetting::kSameCellOrSwap;
    case CollisionSetting::kAdjacent:
      return AbstractionCollisionSetting::kAdjacent;
  }
  return AbstractionCollisionSetting::kSameCell;
}

ContinuousSpec ContinuousForm(const WorldSpec& world) {
  return world.continuous ? *world.continuous : ExpandGridShorthand(world.grid);
}

}  // namespace hush
