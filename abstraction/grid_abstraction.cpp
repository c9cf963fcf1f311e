#include "abstraction/grid_abstraction.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <string>

#include "abstraction/calibration_cache.h"
#include "abstraction/cell_classification.h"
#include "abstraction/physics_slip.h"
#include "planning/memory_estimate.h"
#include "sim/limits.h"

namespace hush {
namespace {

GridMap MapOf(const GridSpec& grid) {
  GridMap map;
  map.rows = grid.rows;
  map.cols = grid.cols;
  for (char c : grid.terrain) {
    map.terrain.push_back(c == 'M'   ? Terrain::kMountain
                          : c == 'W' ? Terrain::kWater
                                     : Terrain::kFree);
  }
  return map;
}

// Whether `to` is reachable from `from` over free cells (4-neighbour moves).
bool Connected(const GridMap& map, GridCell from, GridCell to) {
  std::vector<char> seen(map.terrain.size(), 0);
  std::deque<int> frontier{map.index(from)};
  seen[map.index(from)] = 1;
  while (!frontier.empty()) {
    const int cell = frontier.front();
    frontier.pop_front();
    if (cell == map.index(to)) return true;
    const int r = cell / map.cols, c = cell % map.cols;
    const int dr[4] = {0, -1, 0, 1}, dc[4] = {1, 0, -1, 0};
    for (int k = 0; k < 4; ++k) {
      const int nr = r + dr[k], nc = c + dc[k];
      if (nr < 0 || nr >= map.rows || nc < 0 || nc >= map.cols) continue;
      const int next = nr * map.cols + nc;
      if (seen[next] || map.terrain[next] != Terrain::kFree) continue;
      seen[next] = 1;
      frontier.push_back(next);
    }
  }
  return false;
}

const char* TerrainName(Terrain t) { return t == Terrain::kMountain ? "a mountain" : "water"; }

// Where in the world file a check points: line, and column when known (0: none).
struct Place {
  int line = 0;
  int column = 0;
};

[[noreturn]] void Fail(const WorldSpec& world, Place place, const std::string& message) {
  if (place.column > 0) throw WorldError(world.source, place.line, place.column, message);
  throw WorldError(world.source, place.line, message);
}

// The cells of a world with their terrain and coverage fractions.
struct CellLayout {
  CellGrid cells;
  GridMap map;
  std::vector<double> mountain;
  std::vector<double> water;
};

CellLayout LayoutOf(const WorldSpec& world, const ContinuousSpec& physics) {
  const AbstractionSpec& a = physics.abstraction;
  CellLayout layout{CellGrid{physics.physics.bounds, a.rows, a.cols}, {}, {}, {}};
  if (world.grid.rows > 0) {
    layout.map = MapOf(world.grid);
    for (Terrain t : layout.map.terrain) {
      layout.mountain.push_back(t == Terrain::kMountain ? 1.0 : 0.0);
      layout.water.push_back(t == Terrain::kWater ? 1.0 : 0.0);
    }
    return layout;
  }
  CoverageOptions options;
  options.mountain_threshold = options.water_threshold = a.coverage_threshold;
  CellCoverage coverage = ClassifyCells(layout.cells, physics.physics.terrain, options);
  layout.map = std::move(coverage.map);
  layout.mountain = std::move(coverage.mountain);
  layout.water = std::move(coverage.water);
  return layout;
}

// What a game's dimensions come from: a map's cells, its open cells and
// their mean count of valid moves (stay included).
struct MapSize {
  double cells = 0.0;
  double free = 0.0;
  double moves = 1.0;  // per open cell
};

MapSize SizeOf(const GridMap& map) {
  MapSize size;
  size.cells = static_cast<double>(map.rows) * map.cols;
  double moves = 0.0;
  for (int cell = 0; cell < map.rows * map.cols; ++cell) {
    if (map.terrain[cell] != Terrain::kFree) continue;
    size.free += 1.0;
    for (int action = 0; action < kNumGridActions; ++action) {
      if (GridDestination(map, cell, action) >= 0) moves += 1.0;
    }
  }
  if (size.free > 0.0) size.moves = moves / size.free;
  return size;
}

// The grid game's dimensions: joint states, a bound on the transient ones
// (agents on distinct free cells), and the mean joint successors.
GameDimensions DimensionsOf(const MapSize& size, int agents) {
  GameDimensions game;
  game.joint_states = std::pow(size.cells, agents);
  game.transient_states = 1.0;
  for (int k = 0; k < agents; ++k) game.transient_states *= std::max(0.0, size.free - k);
  game.joint_actions = std::pow(static_cast<double>(kNumGridActions), agents);
  game.successors = std::pow(size.moves, agents);
  return game;
}

std::string Gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
  return text;
}

double SynthesisBytes(const WorldSpec& world, const GameDimensions& game, int threads) {
  SynthesisFootprint synthesis;
  synthesis.threads = threads;
  synthesis.ccp_runs = world.synthesis.multistart ? 3 + world.synthesis.starts : 1;
  synthesis.capped = world.synthesis.max_length.has_value();
  synthesis.ipopt = world.synthesis.solver == SolverSetting::kIpopt;
  synthesis.lp_baseline = world.synthesis.baseline == BaselineSetting::kLp;
  return EstimatePeakBytes(game, synthesis);
}

constexpr double kMaxJointStates = 5e7;
constexpr double kLargestIndex = std::numeric_limits<int>::max();

// Why the synthesis of `agents` robots on a map of `size` cannot run within
// `limit` bytes; empty when it can.
std::string WhyNot(const WorldSpec& world, const MapSize& size, int agents, double limit) {
  const GameDimensions game = DimensionsOf(size, agents);
  char text[200];
  if (game.joint_states > kMaxJointStates) {
    std::snprintf(text, sizeof text,
                  "the joint state space has %.4g states; at most 5e7 are supported",
                  game.joint_states);
    return text;
  }
  std::snprintf(text, sizeof text,
                "%d agents: up to %.0f transient joint states x %.0f joint actions", agents,
                game.transient_states, game.joint_actions);
  const std::string dimensions = text;
  const double pairs = game.transient_states * game.joint_actions;
  if (pairs > kLargestIndex || game.transient_states * (game.successors + 1.0) > kLargestIndex) {
    return "the grid game is too large for 32-bit indices (" + dimensions + ")";
  }
  const double needed = SynthesisBytes(world, game, 0);
  if (needed <= limit) return "";
  return "the synthesis on this grid game would need about " + Gigabytes(needed) + " of memory (" +
         dimensions + "); the limit is " + Gigabytes(limit);
}

// The most cells, at most `size.cells`, whose joint states for `agents`
// robots are within kMaxJointStates (mountains and water count: every cell
// is a local state).
double MostCells(const MapSize& size, int agents) {
  double cells = std::min(size.cells, std::floor(std::pow(kMaxJointStates, 1.0 / agents)));
  while (cells > 1.0 && std::pow(cells, agents) > kMaxJointStates) cells -= 1.0;
  while (cells + 1.0 <= size.cells && std::pow(cells + 1.0, agents) <= kMaxJointStates) {
    cells += 1.0;
  }
  return cells;
}

// The most open cells, from `agents` up to `most`, on which `agents` robots
// fit when the map with `free` open cells is `map_of(free)`; 0 if not even
// `agents` cells do.
template <typename MapOf>
double MostOpenCells(const WorldSpec& world, int agents, double most, double limit, MapOf map_of) {
  auto fits = [&](double free) { return WhyNot(world, map_of(free), agents, limit).empty(); };
  double low = agents, high = most + 1.0;  // fits(low) is asked first; high is beyond
  if (low > most || !fits(low)) return 0.0;
  while (high - low > 1.0) {
    const double mid = std::floor((low + high) / 2.0);
    (fits(mid) ? low : high) = mid;
  }
  return low;
}

// A smaller grid map on which `agents` robots fit: at most so many cells
// (joint states) and so many of them open (memory and indices).
std::string SmallerGridMap(const WorldSpec& world, const MapSize& size, int agents, double limit) {
  const double cells = MostCells(size, agents);
  const double open =
      MostOpenCells(world, agents, std::min(size.free, cells), limit, [&](double free) {
        return MapSize{cells, free, size.moves};
      });
  if (open <= 0.0) return "";
  char text[240];
  if (cells < size.cells) {
    std::snprintf(text, sizeof text,
                  "%d robots on a map of at most %.0f cells, mountains and water included, at "
                  "most %.0f of them open (this map has %.0f cells, %.0f open)",
                  agents, cells, open, size.cells, size.free);
  } else {
    std::snprintf(text, sizeof text, "%d robots on at most %.0f open cells (this map has %.0f)",
                  agents, open, size.free);
  }
  return text;
}

// Fewer rows and cols of a continuous world's abstraction, over the same
// bounds, on which `agents` robots fit (the open share of the cells kept).
std::string CoarserAbstraction(const WorldSpec& world, const MapSize& size, int agents,
                               double limit, const AbstractionSpec& grid) {
  const double open = MostOpenCells(world, agents, size.free, limit, [&](double free) {
    return MapSize{size.cells * free / size.free, free, size.moves};
  });
  if (open <= 0.0) return "";
  const double scale = std::sqrt(open / size.free);
  char text[240];
  std::snprintf(text, sizeof text,
                "%d robots on at most %.0f open cells (this map has %.0f of %d x %d cells: try "
                "abstraction rows: %d, cols: %d)",
                agents, open, size.free, grid.rows, grid.cols,
                std::max(1, static_cast<int>(grid.rows * scale)),
                std::max(1, static_cast<int>(grid.cols * scale)));
  return text;
}

// What would fit instead of `agents` robots on this map: fewer robots, or a
// smaller map (fewer rows and cols of a continuous world's abstraction).
std::string WhatFits(const WorldSpec& world, const MapSize& size, int agents, double limit,
                     const ContinuousSpec& physics) {
  std::vector<std::string> fits;
  for (int fewer = agents - 1; fewer >= 1 && fits.empty(); --fewer) {
    if (WhyNot(world, size, fewer, limit).empty()) {
      fits.push_back(std::to_string(fewer) + (fewer == 1 ? " robot" : " robots") + " on this map");
    }
  }
  const std::string smaller =
      world.grid.rows > 0 ? SmallerGridMap(world, size, agents, limit)
                          : CoarserAbstraction(world, size, agents, limit, physics.abstraction);
  if (!smaller.empty()) fits.push_back(smaller);
  if (fits.empty()) return "";
  return "; what would fit: " + fits[0] + (fits.size() > 1 ? ", or " + fits[1] : "");
}

// Refuses a game with more than 5e7 joint states, or whose synthesis would
// not fit in memory or in int indices, and says what would fit; returns the
// synthesis' estimated peak and the limit it was held to.
SynthesisMemory CheckGameSize(const WorldSpec& world, const GridMap& map, int agents, Place place,
                              const ContinuousSpec& physics,
                              const GridAbstractionOptions& options) {
  const MapSize size = SizeOf(map);
  const bool default_limit = !(options.memory_limit > 0.0);
  const double limit = default_limit ? DefaultMemoryLimit() : options.memory_limit;
  std::string why = WhyNot(world, size, agents, limit);
  if (why.empty()) return {SynthesisBytes(world, DimensionsOf(size, agents), 0), limit};
  if (default_limit && why.find("of memory") != std::string::npos) {
    why += " (3/4 of this machine's memory)";
  }
  Fail(world, place, why + WhatFits(world, size, agents, limit, physics));
}

// An agent's cells with where the file gives them, and how messages name it.
struct AgentPlaces {
  std::string who;
  std::string in;  // "in " a grid world's cell, "in a cell of " a continuous world's
  Place start;
  Place goal;
};

std::vector<AgentPlaces> PlacesOf(const WorldSpec& world, const ContinuousSpec& physics) {
  std::vector<AgentPlaces> places;
  if (world.grid.rows > 0) {
    for (size_t i = 0; i < world.grid.agents.size(); ++i) {
      const GridAgentSpec& spec = world.grid.agents[i];
      places.push_back(
          {"agent " + std::to_string(i + 1), "in ", {spec.start_line}, {spec.goal_line}});
    }
    return places;
  }
  for (size_t i = 0; i < physics.physics.robots.size(); ++i) {
    const SourceMark mark = physics.robot_marks[i];
    const Place place{mark.line, mark.column};
    places.push_back(
        {"robot '" + physics.physics.robots[i].name + "'", "in a cell of ", place, place});
  }
  return places;
}

std::vector<GridAgent> AgentsOf(const WorldSpec& world, const ContinuousSpec& physics,
                                const CellLayout& layout) {
  if (world.grid.rows > 0) {
    std::vector<GridAgent> agents;
    for (const GridAgentSpec& spec : world.grid.agents) {
      agents.push_back({{spec.start_row, spec.start_col}, {spec.goal_row, spec.goal_col}});
    }
    return agents;
  }
  // The cells holding each robot's centre and its goal region's centre;
  // CheckAgents judges their terrain.
  const std::vector<GoalRegion> goals = GoalRegions(physics.goals);
  std::vector<GridAgent> agents;
  for (size_t i = 0; i < physics.physics.robots.size(); ++i) {
    const int start = layout.cells.CellOf(physics.physics.robots[i].start);
    const int end = layout.cells.CellOf(GoalCentre(goals[i]));
    const int cols = layout.cells.cols;
    agents.push_back({{start / cols, start % cols}, {end / cols, end % cols}});
  }
  return agents;
}

// Starts and goals on free cells, distinct, each goal reachable from its start.
void CheckAgents(const WorldSpec& world, const GridMap& map, const std::vector<GridAgent>& agents,
                 const std::vector<AgentPlaces>& places) {
  for (size_t i = 0; i < agents.size(); ++i) {
    const GridAgent& agent = agents[i];
    const AgentPlaces& at = places[i];
    const Terrain start = map.at(agent.start.row, agent.start.col);
    const Terrain goal = map.at(agent.goal.row, agent.goal.col);
    if (start != Terrain::kFree) {
      Fail(world, at.start, at.who + " starts " + at.in + TerrainName(start));
    }
    if (goal != Terrain::kFree) {
      Fail(world, at.goal, at.who + " has its goal " + at.in + TerrainName(goal));
    }
    if (!Connected(map, agent.start, agent.goal)) {
      Fail(world, at.goal,
           at.who + "'s goal is unreachable from its start (mountains and water block it)");
    }
    for (size_t j = 0; j < i; ++j) {
      if (map.index(agents[j].start) == map.index(agent.start)) {
        Fail(world, at.start, at.who + " starts in the same cell as " + places[j].who);
      }
      if (map.index(agents[j].goal) == map.index(agent.goal)) {
        Fail(world, at.goal, at.who + " has the same goal as " + places[j].who);
      }
    }
  }
}

// The calibration options of the caller or of the world (abstraction.calibrate),
// with the closed loop's epoch and grid slip.
std::optional<CalibrationOptions> CalibrationOf(const ContinuousSpec& physics,
                                                const CellGrid& cells,
                                                const GridAbstractionOptions& options) {
  const std::optional<CalibrationSetting>& setting = physics.abstraction.calibrate;
  if (!options.calibrate && !setting) return std::nullopt;
  // Built as a value, not assigned into an empty optional (g++ 12 then warns
  // of the std::function inside as maybe uninitialized, under sanitizers).
  CalibrationOptions calibration =
      options.calibrate ? *options.calibrate
                        : CalibrationOptions{.trials = setting->samples, .seed = setting->seed};
  calibration.epoch_duration =
      physics.epoch > 0.0 ? physics.epoch : DecisionEpoch(cells, physics.physics);
  calibration.grid_slip = PhysicsGridSlip(physics);
  calibration.threads = options.threads;
  return calibration;
}

bool SameBody(const RobotSpec& a, const RobotSpec& b) {
  return a.radius == b.radius && a.density == b.density &&
         a.limits.max_speed == b.limits.max_speed &&
         a.limits.max_acceleration == b.limits.max_acceleration;
}

// One calibration per distinct robot body, shared by the robots with it.
std::vector<SlipCalibration> Calibrate(const WorldSpec& world, const ContinuousSpec& physics,
                                       const CellLayout& layout, CalibrationOptions calibration,
                                       const std::vector<AgentPlaces>& places,
                                       const GridAbstractionOptions& options) {
  const std::vector<RobotSpec>& robots = physics.physics.robots;
  std::vector<SlipCalibration> calibrations;
  for (size_t i = 0; i < robots.size(); ++i) {
    size_t same = 0;
    while (same < i && !SameBody(robots[same], robots[i])) ++same;
    if (same < i) {
      calibrations.push_back(calibrations[same]);
      continue;
    }
    if (options.progress) {
      calibration.progress = [&options, stage = "slip calibration of '" + robots[i].name + "'"](
                                 long long done, long long total) {
        options.progress(stage, done, total);
      };
    }
    try {
      calibrations.push_back(CachedCalibrateSlip(options.calibration_cache, physics.physics,
                                                 static_cast<int>(i), layout.cells, layout.map,
                                                 calibration));
    } catch (const std::invalid_argument& error) {
      Fail(world, places[i].start, places[i].who + ": slip calibration: " + error.what());
    }
  }
  return calibrations;
}

CollisionModel CollisionOf(const WorldSpec& world, const ContinuousSpec& physics,
                           const CellGrid& cells) {
  const CollisionRule rule = ToCollisionRule(physics.abstraction.collision);
  if (world.grid.rows > 0) return CollisionModel{.rule = rule};
  return PhysicalCollisions(cells, physics.physics, rule);
}

// The starts must not collide, and some joint policy must reach the target.
void CheckInitialState(const WorldSpec& world, const ContinuousSpec& physics,
                       const MarkovGame& game, const ReachAvoidAnalysis& analysis, Place place) {
  if (game.IsAvoid(game.initial_state())) {
    const std::string_view rule =
        SettingNameOf(kAbstractionCollisionNames, physics.abstraction.collision);
    Fail(world, place,
         "the agents' starts already collide (collision rule " + std::string(rule) + ")");
  }
  if (analysis.state_class[game.initial_state()] == StateClass::kDeadEnd) {
    Fail(world, place, "no joint policy can bring all agents to their goals without a collision");
  }
}

}  // namespace

CollisionRule ToCollisionRule(AbstractionCollisionSetting setting) {
  switch (setting) {
    case AbstractionCollisionSetting::kSameCell:
      return CollisionRule::kSameCell;
    case AbstractionCollisionSetting::kSameCellOrSwap:
      return CollisionRule::kSameCellOrSwap;
    case AbstractionCollisionSetting::kAdjacent:
      return CollisionRule::kAdjacent;
    case AbstractionCollisionSetting::kCentreDistance:
      return CollisionRule::kCentreDistance;
    case AbstractionCollisionSetting::kNoSwap:
      return CollisionRule::kNoSwap;
  }
  return CollisionRule::kSameCell;
}

double EstimateSynthesisBytes(const WorldSpec& world, int threads) {
  const ContinuousSpec physics = ContinuousForm(world);
  const CellLayout layout = LayoutOf(world, physics);
  return SynthesisBytes(world, DimensionsOf(SizeOf(layout.map), physics.physics.robots.size()),
                        threads);
}

namespace {

// A world's cells and agents, checked: what BuildGridAbstraction starts from.
struct CheckedLayout {
  ContinuousSpec physics;
  CellLayout layout;
  std::vector<AgentPlaces> places;
  std::vector<GridAgent> agents;
  Place layout_place;
  SynthesisMemory memory;
};

CheckedLayout CheckLayout(const WorldSpec& world, const GridAbstractionOptions& options) {
  const bool grid = world.grid.rows > 0;
  CheckedLayout checked{ContinuousForm(world), {}, {}, {}, {}, {}};
  const ContinuousSpec& physics = checked.physics;
  const Place whole = grid ? Place{world.grid.line} : Place{physics.line};
  checked.layout_place = grid ? Place{world.grid.layout_line} : whole;
  const int robots = static_cast<int>(physics.physics.robots.size());
  if (robots > limits::kAgents) {
    Fail(world, whole, "at most " + std::to_string(limits::kAgents) + " agents are supported");
  }
  checked.layout = LayoutOf(world, physics);
  checked.places = PlacesOf(world, physics);
  checked.agents = AgentsOf(world, physics, checked.layout);
  CheckAgents(world, checked.layout.map, checked.agents, checked.places);
  checked.memory =
      CheckGameSize(world, checked.layout.map, robots, checked.layout_place, physics, options);
  return checked;
}

}  // namespace

GameDimensions CheckGridWorld(const WorldSpec& world, const GridAbstractionOptions& options) {
  const CheckedLayout checked = CheckLayout(world, options);
  return DimensionsOf(SizeOf(checked.layout.map), static_cast<int>(checked.agents.size()));
}

GridAbstraction BuildGridAbstraction(const WorldSpec& world,
                                     const GridAbstractionOptions& options) {
  CheckedLayout checked = CheckLayout(world, options);
  ContinuousSpec& physics = checked.physics;
  CellLayout& layout = checked.layout;
  const std::vector<AgentPlaces>& places = checked.places;
  std::vector<GridAgent>& agents = checked.agents;
  const Place layout_place = checked.layout_place;
  const int robots = static_cast<int>(agents.size());

  const std::optional<CalibrationOptions> calibrate = CalibrationOf(physics, layout.cells, options);
  std::vector<SlipCalibration> calibration;
  std::vector<LocalMdp> mdps;
  double slip = std::numeric_limits<double>::quiet_NaN();
  if (calibrate) {
    calibration = Calibrate(world, physics, layout, *calibrate, places, options);
    for (const SlipCalibration& c : calibration) mdps.push_back(c.mdp);
  } else {
    slip = physics.abstraction.slip;
    mdps.assign(robots, MakeGridMdp(layout.map, slip));
  }
  CollisionModel collision = CollisionOf(world, physics, layout.cells);
  MarkovGame game = MakeGridGame(layout.map, agents, std::move(mdps), collision);
  ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  CheckInitialState(world, physics, game, analysis, layout_place);
  return GridAbstraction{.map = std::move(layout.map),
                         .agents = std::move(agents),
                         .collision = std::move(collision),
                         .game = std::move(game),
                         .analysis = std::move(analysis),
                         .physics = std::move(physics),
                         .cells = layout.cells,
                         .mountain_coverage = std::move(layout.mountain),
                         .water_coverage = std::move(layout.water),
                         .calibration = std::move(calibration),
                         .slip = slip,
                         .memory = checked.memory};
}

}  // namespace hush
