#include "abstraction/grid_abstraction.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <string>

#include "planning/memory_estimate.h"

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

// The grid game's dimensions from the map: joint states, a bound on the
// transient ones (agents on distinct free cells), and the mean joint
// successors (each agent's mean count of valid moves, stay included).
GameDimensions DimensionsOf(const GridSpec& grid) {
  const double agents = static_cast<double>(grid.agents.size());
  const double cells = static_cast<double>(grid.rows) * grid.cols;
  double free = 0.0;
  double moves = 0.0;
  const int dr[4] = {0, -1, 0, 1}, dc[4] = {1, 0, -1, 0};
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      if (grid.terrain[r * grid.cols + c] != '.') continue;
      free += 1.0;
      moves += 1.0;
      for (int k = 0; k < 4; ++k) {
        const int nr = r + dr[k], nc = c + dc[k];
        const bool inside = nr >= 0 && nr < grid.rows && nc >= 0 && nc < grid.cols;
        if (inside && grid.terrain[nr * grid.cols + nc] != 'M') moves += 1.0;
      }
    }
  }
  GameDimensions game;
  game.joint_states = std::pow(cells, agents);
  game.transient_states = 1.0;
  for (int k = 0; k < static_cast<int>(grid.agents.size()); ++k) {
    game.transient_states *= std::max(0.0, free - k);
  }
  game.joint_actions = std::pow(static_cast<double>(kNumGridActions), agents);
  game.successors = free > 0.0 ? std::pow(moves / free, agents) : 1.0;
  return game;
}

std::string Gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
  return text;
}

// Refuses a game with more than 5e7 joint states, or whose synthesis would
// not fit in memory or in int indices.
void CheckGameSize(const WorldSpec& world, const GridAbstractionOptions& options) {
  const GameDimensions game = DimensionsOf(world.grid);
  if (game.joint_states > 5e7) {
    char states[64];
    std::snprintf(states, sizeof states, "%.4g", game.joint_states);
    throw WorldError(
        world.source, world.grid.line,
        std::string("the joint state space has ") + states + " states; at most 5e7 are supported");
  }
  const double pairs = game.transient_states * game.joint_actions;
  char size[160];
  std::snprintf(size, sizeof size,
                "%zu agents: up to %.0f transient joint states x %.0f joint actions",
                world.grid.agents.size(), game.transient_states, game.joint_actions);
  constexpr double kLargestIndex = std::numeric_limits<int>::max();
  if (pairs > kLargestIndex || game.transient_states * (game.successors + 1.0) > kLargestIndex) {
    throw WorldError(world.source, world.grid.line,
                     std::string("the grid game is too large for 32-bit indices (") + size + ")");
  }
  const double needed = EstimateSynthesisBytes(world);
  const bool default_limit = !(options.memory_limit > 0.0);
  const double limit = default_limit ? DefaultMemoryLimit() : options.memory_limit;
  if (needed > limit) {
    throw WorldError(world.source, world.grid.line,
                     "the synthesis on this grid game would need about " + Gigabytes(needed) +
                         " of memory (" + size + "); the limit is " + Gigabytes(limit) +
                         (default_limit ? " (3/4 of this machine's memory)" : ""));
  }
}

}  // namespace

double EstimateSynthesisBytes(const WorldSpec& world, int threads) {
  SynthesisFootprint synthesis;
  synthesis.threads = threads;
  synthesis.ccp_runs = world.synthesis.multistart ? 3 + world.synthesis.starts : 1;
  synthesis.capped = world.synthesis.max_length.has_value();
  synthesis.ipopt = world.synthesis.solver == SolverSetting::kIpopt;
  synthesis.lp_baseline = world.synthesis.baseline == BaselineSetting::kLp;
  return EstimatePeakBytes(DimensionsOf(world.grid), synthesis);
}

GridAbstraction BuildGridAbstraction(const WorldSpec& world,
                                     const GridAbstractionOptions& options) {
  const GridSpec& grid = world.grid;
  const auto& file = world.source;
  if (grid.rows == 0 && world.continuous) {
    throw WorldError(file, world.continuous->line,
                     "this world is continuous only, and grid games are built from `grid:` "
                     "worlds in this version: `hush abstract` prints its grid as a grid world "
                     "to synthesize on");
  }
  GridMap map = MapOf(grid);
  std::vector<GridAgent> agents;
  for (size_t i = 0; i < grid.agents.size(); ++i) {
    const GridAgentSpec& spec = grid.agents[i];
    const std::string who = "agent " + std::to_string(i + 1);
    GridAgent agent{{spec.start_row, spec.start_col}, {spec.goal_row, spec.goal_col}};
    const Terrain start = map.at(spec.start_row, spec.start_col);
    const Terrain goal = map.at(spec.goal_row, spec.goal_col);
    if (start != Terrain::kFree) {
      throw WorldError(file, spec.start_line, who + " starts in " + TerrainName(start));
    }
    if (goal != Terrain::kFree) {
      throw WorldError(file, spec.goal_line, who + " has its goal in " + TerrainName(goal));
    }
    if (!Connected(map, agent.start, agent.goal)) {
      throw WorldError(
          file, spec.goal_line,
          who + "'s goal is unreachable from its start (mountains and water block it)");
    }
    for (size_t j = 0; j < i; ++j) {
      if (map.index(agents[j].start) == map.index(agent.start)) {
        throw WorldError(file, spec.start_line,
                         who + " starts in the same cell as agent " + std::to_string(j + 1));
      }
      if (map.index(agents[j].goal) == map.index(agent.goal)) {
        throw WorldError(file, spec.goal_line,
                         who + " has the same goal as agent " + std::to_string(j + 1));
      }
    }
    agents.push_back(agent);
  }
  if (agents.size() > static_cast<size_t>(limits::kAgents)) {
    throw WorldError(file, grid.line,
                     "at most " + std::to_string(limits::kAgents) + " agents are supported");
  }
  CheckGameSize(world, options);
  const CollisionRule rule = grid.collision == CollisionSetting::kAdjacent
                                 ? CollisionRule::kAdjacent
                                 : CollisionRule::kSameCell;
  MarkovGame game = MakeGridGame(map, agents, grid.slip, rule);
  ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  if (game.IsAvoid(game.initial_state())) {
    throw WorldError(file, grid.layout_line, "the agents' starts already collide");
  }
  if (analysis.state_class[game.initial_state()] == StateClass::kDeadEnd) {
    throw WorldError(file, grid.layout_line,
                     "no joint policy can bring all agents to their goals without a collision");
  }
  return GridAbstraction{std::move(map), std::move(agents), rule, std::move(game),
                         std::move(analysis)};
}

}  // namespace hush
