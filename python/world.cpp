// hush.load_world, hush.World and hush.Grid: a world file as Python sees it,
// its continuous form (robots, terrain, bounds) and its grid game (layout,
// cell classes, coverage, local transition matrices, starts and goals).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "abstraction/calibration_cache.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace hush::python {

World::World(WorldSpec spec)
    : spec_(std::make_shared<const WorldSpec>(std::move(spec))),
      continuous_(ContinuousForm(*spec_)) {}

const std::shared_ptr<const GridAbstraction>& World::grid() const {
  py::gil_scoped_release release;  // a calibration may take minutes
  const std::lock_guard<std::mutex> lock(building_);
  if (!grid_) {
    GridAbstractionOptions options;
    options.calibration_cache = DefaultCalibrationCache().value_or(std::filesystem::path());
    grid_ = std::make_shared<const GridAbstraction>(BuildGridAbstraction(*spec_, options));
  }
  return grid_;
}

std::shared_ptr<World> WorldArgument(const py::object& world) {
  if (py::isinstance<World>(world)) return world.cast<std::shared_ptr<World>>();
  const auto path = world.cast<std::filesystem::path>();
  return std::make_shared<World>(LoadWorld(path));
}

namespace {

constexpr int kCircleVertices = 64;  // a circle's outline in World.terrain

py::array_t<double> Point(Vec2 p) { return MoveToArray<double>({p.x, p.y}, {2}); }

// The outline of a shape as an (n, 2) array (a circle: kCircleVertices points).
py::array_t<double> Vertices(const Shape& shape) {
  std::vector<double> xy;
  auto add = [&](Vec2 p) {
    xy.push_back(p.x);
    xy.push_back(p.y);
  };
  if (const auto* polygon = std::get_if<Polygon>(&shape)) {
    for (Vec2 p : polygon->vertices) add(p);
  } else if (const auto* box = std::get_if<Box>(&shape)) {
    add(box->min), add({box->max.x, box->min.y}), add(box->max), add({box->min.x, box->max.y});
  } else {
    const auto& circle = std::get<Circle>(shape);
    for (int k = 0; k < kCircleVertices; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / kCircleVertices;
      add(circle.center + circle.radius * Vec2{std::cos(angle), std::sin(angle)});
    }
  }
  const auto n = static_cast<py::ssize_t>(xy.size() / 2);
  return MoveToArray(std::move(xy), {n, 2});
}

// {"kind": polygon | box | circle, "vertices": (n, 2)} and the box's or circle's numbers.
py::dict ShapeDict(const Shape& shape) {
  py::dict d;
  d["vertices"] = Vertices(shape);
  if (std::holds_alternative<Polygon>(shape)) {
    d["shape"] = "polygon";
  } else if (const auto* box = std::get_if<Box>(&shape)) {
    d["shape"] = "box";
    d["min"] = Point(box->min);
    d["max"] = Point(box->max);
  } else {
    const auto& circle = std::get<Circle>(shape);
    d["shape"] = "circle";
    d["center"] = Point(circle.center);
    d["radius"] = circle.radius;
  }
  return d;
}

Vec2 ShapeCentre(const Shape& shape) {
  if (const auto* box = std::get_if<Box>(&shape)) return 0.5 * (box->min + box->max);
  if (const auto* circle = std::get_if<Circle>(&shape)) return circle->center;
  return {};
}

py::list Robots(const World& world) {
  py::list robots;
  const ContinuousSpec& c = world.continuous();
  for (std::size_t i = 0; i < c.physics.robots.size(); ++i) {
    const RobotSpec& r = c.physics.robots[i];
    py::dict robot;
    robot["name"] = r.name;
    robot["radius"] = r.radius;
    robot["start"] = Point(r.start);
    robot["goal"] = Point(ShapeCentre(c.goals[i]));
    robot["goal_region"] = ShapeDict(c.goals[i]);
    robot["max_speed"] = r.limits.max_speed;
    robot["max_acceleration"] = r.limits.max_acceleration;
    robots.append(robot);
  }
  return robots;
}

py::list TerrainList(const World& world) {
  py::list terrain;
  for (const TerrainSpec& t : world.continuous().physics.terrain) {
    py::dict item = ShapeDict(t.shape);
    item["kind"] = std::string(SettingNameOf(kTerrainKindNames, t.kind));
    terrain.append(item);
  }
  return terrain;
}

// T[s, a, s'] of agent `agent`'s local MDP, dense.
py::array_t<double> TransitionMatrix(const GridAbstraction& grid, int agent) {
  const LocalMdp& mdp = grid.game.agent(agent);
  const int states = mdp.num_states(), actions = mdp.num_actions();
  std::vector<double> t(static_cast<std::size_t>(states) * actions * states, 0.0);
  for (int s = 0; s < states; ++s) {
    for (int a = 0; a < actions; ++a) {
      for (const Successor& next : mdp.Successors(s, a)) {
        t[(static_cast<std::size_t>(s) * actions + a) * states + next.state] += next.probability;
      }
    }
  }
  return MoveToArray(std::move(t), {states, actions, states});
}

std::vector<int> AgentCells(const GridAbstraction& grid, bool goals) {
  std::vector<int> cells;
  for (const GridAgent& agent : grid.agents)
    cells.push_back(grid.map.index(goals ? agent.goal : agent.start));
  return cells;
}

// "." free, "M" mountain, "W" water, one string per row.
std::vector<std::string> Layout(const GridMap& map) {
  std::vector<std::string> rows;
  for (int r = 0; r < map.rows; ++r) {
    std::string row;
    for (int c = 0; c < map.cols; ++c) {
      const Terrain t = map.at(r, c);
      row += t == Terrain::kFree ? '.' : t == Terrain::kMountain ? 'M' : 'W';
    }
    rows.push_back(row);
  }
  return rows;
}

py::dict CellGridDict(const CellGrid& cells) {
  py::dict d;
  d["rows"] = cells.rows;
  d["cols"] = cells.cols;
  d["bounds"] = MoveToArray<double>(
      {cells.bounds.min.x, cells.bounds.min.y, cells.bounds.max.x, cells.bounds.max.y}, {2, 2});
  d["cell_size"] = MoveToArray<double>({cells.cell_width(), cells.cell_height()}, {2});
  return d;
}

void BindGrid(py::module_& m) {
  py::class_<GridAbstraction, std::shared_ptr<GridAbstraction>>(m, "Grid", R"doc(
The grid Markov game of a world (World.grid()). Cells are numbered
row * cols + col, row 0 at the top; local actions are right, up, left, down,
stay (Grid.actions); joint indices are mixed radix, agent 0 most significant.
Arrays view the game's own memory where it holds them (read-only).)doc")
      .def_property_readonly("rows", [](const GridAbstraction& g) { return g.map.rows; })
      .def_property_readonly("cols", [](const GridAbstraction& g) { return g.map.cols; })
      .def_property_readonly(
          "actions",
          [](const GridAbstraction&) {
            return std::vector<std::string>{"right", "up", "left", "down", "stay"};
          },
          "The local actions in index order.")
      .def_property_readonly(
          "layout", [](const GridAbstraction& g) { return Layout(g.map); },
          "One string per row: '.' free, 'M' mountain, 'W' water.")
      .def_property_readonly(
          "cell_classes",
          [](py::object self) {
            const auto& g = self.cast<const GridAbstraction&>();
            static_assert(sizeof(Terrain) == 1);
            return ViewArray(reinterpret_cast<const std::uint8_t*>(g.map.terrain.data()),
                             {g.map.rows, g.map.cols}, self);
          },
          "(rows, cols) uint8: 0 free, 1 mountain, 2 water.")
      .def_property_readonly(
          "mountain_coverage",
          [](py::object self) {
            const auto& g = self.cast<const GridAbstraction&>();
            return ViewArray(g.mountain_coverage.data(), {g.map.rows, g.map.cols}, self);
          },
          "(rows, cols) float64: the fraction of each cell under mountains.")
      .def_property_readonly(
          "water_coverage",
          [](py::object self) {
            const auto& g = self.cast<const GridAbstraction&>();
            return ViewArray(g.water_coverage.data(), {g.map.rows, g.map.cols}, self);
          },
          "(rows, cols) float64: the fraction of each cell under water.")
      .def("transitions", &TransitionMatrix, py::arg("agent"),
           "Agent `agent`'s local transition matrix T[s, a, s'] as a (cells, 5, cells) float64 "
           "array (rows sum to 1).")
      .def_property_readonly(
          "transition_matrices",
          [](const GridAbstraction& g) {
            py::list out;
            for (int i = 0; i < g.game.num_agents(); ++i) out.append(TransitionMatrix(g, i));
            return out;
          },
          "Every agent's Grid.transitions(agent), in agent order.")
      .def_property_readonly(
          "starts", [](const GridAbstraction& g) { return AgentCells(g, false); },
          "Each agent's start cell.")
      .def_property_readonly(
          "goals", [](const GridAbstraction& g) { return AgentCells(g, true); },
          "Each agent's goal cell.")
      .def_property_readonly("num_agents",
                             [](const GridAbstraction& g) { return g.game.num_agents(); })
      .def_property_readonly("num_joint_states",
                             [](const GridAbstraction& g) { return g.game.num_joint_states(); })
      .def_property_readonly("num_joint_actions",
                             [](const GridAbstraction& g) { return g.game.num_joint_actions(); })
      .def_property_readonly("initial_state",
                             [](const GridAbstraction& g) { return g.game.initial_state(); })
      .def_property_readonly(
          "slip", [](const GridAbstraction& g) { return g.slip; },
          "The paper's slip probability (NaN when calibrated).")
      .def_property_readonly("swaps_collide",
                             [](const GridAbstraction& g) { return g.game.swaps_collide(); })
      .def_property_readonly(
          "cell_grid", [](const GridAbstraction& g) { return CellGridDict(g.cells); },
          "The cells in metres: rows, cols, bounds [[xmin, ymin], [xmax, ymax]], "
          "cell_size [width, height].")
      .def(
          "encode_state",
          [](const GridAbstraction& g, const std::vector<int>& cells) {
            if (static_cast<int>(cells.size()) != g.game.num_agents()) {
              throw std::invalid_argument("encode_state: one cell per agent needed");
            }
            for (int c : cells) {
              if (c < 0 || c >= g.cells.cell_count())
                throw std::invalid_argument("encode_state: cell out of range");
            }
            return g.game.EncodeState(cells);
          },
          py::arg("cells"), "The joint state of the agents' cells.")
      .def(
          "decode_state",
          [](const GridAbstraction& g, int state) {
            if (state < 0 || state >= g.game.num_joint_states())
              throw std::invalid_argument("decode_state: state out of range");
            std::vector<int> cells(g.game.num_agents());
            g.game.DecodeState(state, cells);
            return cells;
          },
          py::arg("state"), "The agents' cells of a joint state.")
      .def(
          "is_target", [](const GridAbstraction& g, int s) { return g.game.IsTarget(s); },
          py::arg("state"))
      .def(
          "is_avoid", [](const GridAbstraction& g, int s) { return g.game.IsAvoid(s); },
          py::arg("state"))
      .def_property_readonly(
          "transient_states", [](const GridAbstraction& g) { return g.analysis.transient; },
          "The joint states from which an episode goes on (a policy's rows are used there).");
}

}  // namespace

void BindWorld(py::module_& m) {
  BindGrid(m);
  py::class_<World, std::shared_ptr<World>>(m, "World", R"doc(
A world file, loaded (hush.load_world). Its continuous form: robots,
terrain polygons and bounds in metres (grid worlds: 1 m cells); World.grid()
is the grid game planned on.)doc")
      .def_property_readonly("name", [](const World& w) { return w.spec().name; })
      .def_property_readonly("description", [](const World& w) { return w.spec().description; })
      .def_property_readonly(
          "evaluation_seed", [](const World& w) { return w.spec().evaluation.seed; },
          "evaluation.seed: the seed hush.evaluate uses by default.")
      .def_property_readonly(
          "max_steps", [](const World& w) { return w.spec().evaluation.max_steps; },
          "evaluation.max_steps: decision epochs before a timeout.")
      .def_property_readonly(
          "source", [](const World& w) { return w.spec().source.string(); },
          "The world file's path.")
      .def_property_readonly(
          "continuous", [](const World& w) { return w.spec().continuous.has_value(); },
          "Whether the file is a continuous world (else a grid world).")
      .def_property_readonly(
          "robots", &Robots,
          "Per robot a dict: name, radius (m), start and goal (m, (2,) arrays; the "
          "goal is the centre of goal_region), goal_region, max_speed (m/s), "
          "max_acceleration (m/s^2).")
      .def_property_readonly(
          "terrain", &TerrainList,
          "Per terrain item a dict: kind (mountain | water), shape (polygon | box | "
          "circle), vertices ((n, 2) array, m; a circle as 64 points), and min/max "
          "(box) or center/radius (circle).")
      .def_property_readonly(
          "bounds",
          [](const World& w) {
            const Box& b = w.continuous().physics.bounds;
            return MoveToArray<double>({b.min.x, b.min.y, b.max.x, b.max.y}, {2, 2});
          },
          "[[xmin, ymin], [xmax, ymax]] in metres.")
      .def_property_readonly(
          "cell_grid", [](const World& w) { return CellGridDict(w.grid()->cells); },
          "The abstraction's cells (Grid.cell_grid).")
      .def(
          "grid", [](const World& w) { return std::const_pointer_cast<GridAbstraction>(w.grid()); },
          "The grid Markov game (built on first use; a world that calibrates its slip runs the "
          "calibration then).")
      .def("__repr__", [](const World& w) {
        return "<hush.World '" + w.spec().name + "', " +
               std::to_string(w.continuous().physics.robots.size()) + " robots>";
      });

  m.def(
      "load_world",
      [](const std::filesystem::path& path) { return std::make_shared<World>(LoadWorld(path)); },
      py::arg("path"), R"doc(
Loads a world file (docs/world-format.md). Raises hush.WorldError (a
ValueError) with "file:line:column: message" on a bad file.)doc");
}

}  // namespace hush::python
