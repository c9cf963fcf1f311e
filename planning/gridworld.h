// Gridworld local MDPs with the paper's slip semantics and the grid Markov
// game built from them (paper section 8, appendix D).
#pragma once

#include <cstdint>
#include <vector>

#include "planning/markov_game.h"

namespace hush {

enum class Terrain : std::uint8_t { kFree = 0, kMountain = 1, kWater = 2 };

// Local grid actions, in the public order.
enum GridAction : int { kRight = 0, kUp = 1, kLeft = 2, kDown = 3, kStay = 4 };
inline constexpr int kNumGridActions = 5;

struct GridCell {
  int row = 0;  // 0 is the top row
  int col = 0;
};

// Terrain of a rows x cols grid, row major, row 0 at the top.
struct GridMap {
  int rows = 0;
  int cols = 0;
  std::vector<Terrain> terrain;
  Terrain at(int row, int col) const { return terrain[row * cols + col]; }
  int index(GridCell cell) const { return cell.row * cols + cell.col; }
};

// Which joint states count as collisions.
enum class CollisionRule : std::uint8_t {
  kSameCell,  // two agents in one cell
  kAdjacent,  // two agents in one cell or in 4-neighbouring cells
};

struct GridAgent {
  GridCell start;
  GridCell goal;
};

// The local MDP of one agent on `map`. From a cell the valid moves are the
// actions whose destination is on the map and not a mountain (stay is always
// valid). A valid action reaches its destination with probability 1 - slip and
// each other valid move's destination with slip / (valid moves - 1); an invalid
// action spreads its whole probability uniformly over the valid moves. Mountain
// cells (never entered) keep every action as a self loop. Throws
// std::invalid_argument for slip outside [0, 1).
LocalMdp MakeGridMdp(const GridMap& map, double slip);

// The reach-avoid game: target = every agent at its goal; avoid = collision
// under `rule` or any agent in water.
MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents, double slip,
                        CollisionRule rule);

}  // namespace hush
