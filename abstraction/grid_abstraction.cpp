#include "abstraction/grid_abstraction.h"

#include <deque>
#include <string>

namespace hush {
namespace {

GridMap MapOf(const GridSpec& grid) {
  GridMap map;
  map.rows = grid.rows;
  map.cols = grid.cols;
  for (char c : grid.terrain) {
    map.terrain.push_back(c == 'M' ? Terrain::kMountain : c == 'W' ? Terrain::kWater : Terrain::kFree);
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

}  // namespace

GridProblem BuildGridProblem(const WorldSpec& world) {
  const GridSpec& grid = world.grid;
  const auto& file = world.source;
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
      throw WorldError(file, spec.goal_line,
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
  if (agents.size() > 8) throw WorldError(file, grid.line, "at most 8 agents are supported");
  double joint_states = 1.0;
  for (size_t i = 0; i < agents.size(); ++i) joint_states *= map.rows * map.cols;
  if (joint_states > 5e7) {
    throw WorldError(file, grid.line,
                     "the joint state space has " + std::to_string(joint_states) +
                         " states; at most 5e7 are supported");
  }
  const CollisionRule rule =
      grid.collision == "adjacent" ? CollisionRule::kAdjacent : CollisionRule::kSameCell;
  MarkovGame game = MakeGridGame(map, agents, grid.slip, rule);
  ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  if (game.IsAvoid(game.initial_state())) {
    throw WorldError(file, grid.layout_line, "the agents' starts already collide");
  }
  if (analysis.state_class[game.initial_state()] == StateClass::kDeadEnd) {
    throw WorldError(file, grid.layout_line,
                     "no joint policy can bring all agents to their goals without a collision");
  }
  return GridProblem{std::move(map), std::move(agents), rule, std::move(game),
                     std::move(analysis)};
}

}  // namespace hush
