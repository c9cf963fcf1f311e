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
  kSameCell,        // two agents in one cell (the paper's rule)
  kSameCellOrSwap,  // kSameCell, and a step in which two agents exchange cells
  kAdjacent,        // two agents in one cell or in 4-neighbouring cells
  kCentreDistance,  // agents whose cell centres are closer than their discs plus a margin
  kNoSwap,          // kCentreDistance, and also 4-neighbouring cells (see CollisionModel)
};

// The collision rule of a grid game, with the geometry kCentreDistance needs:
// agents i and j collide in a joint state when the distance between the
// centres of their cells, sqrt((dr * cell_height)^2 + (dc * cell_width)^2),
// is below radius[i] + radius[j] + min_separation: robots at rest on those
// centres would touch or violate the physics' minimum separation. Same cell
// always collides then; adjacent cells when the threshold exceeds the cell size.
// Swaps (two agents exchanging cells in one step) are transitions, not
// states: kSameCellOrSwap makes them collisions of the game's transitions
// (MarkovGame::swaps_collide), the vertex and edge conflicts of multi-agent
// path finding, which is what bodies in the physics see. The state rules do
// not: a swap can only begin from 4-neighbouring cells, so kNoSwap, which
// adds those to kCentreDistance, rules every swap out, and with it every plan
// that passes a teammate at one cell's distance (on a four-robot crossing of
// 17 open cells the maximum reach-avoid probability falls from 0.9963 under
// kSameCellOrSwap to 0.7545). kCentreDistance and kNoSwap take the geometry
// below.
struct CollisionModel {
  CollisionRule rule = CollisionRule::kSameCell;
  double cell_width = 1.0;          // m, geometric rules only: extent of a column
  double cell_height = 1.0;         // m, geometric rules only: extent of a row
  std::vector<double> radius = {};  // m, geometric rules only: one disc radius per agent
  double min_separation = 0.0;      // m, geometric rules only: required surface gap
};

struct GridAgent {
  GridCell start;
  GridCell goal;
};

// The destination of local `action` from `cell` (row * cols + col), or -1
// when the move leaves the map or enters a mountain; kStay gives `cell`.
int GridDestination(const GridMap& map, int cell, int action);

// The local MDP of one agent on `map`. From a cell the valid moves are the
// actions whose destination is on the map and not a mountain (stay is always
// valid). A valid action reaches its destination with probability 1 - slip and
// each other valid move's destination with slip / (valid moves - 1); an invalid
// action spreads its whole probability uniformly over the valid moves. Mountain
// cells (never entered) keep every action as a self loop. Throws
// std::invalid_argument for slip outside [0, 1).
LocalMdp MakeGridMdp(const GridMap& map, double slip);

// The reach-avoid game: target = every agent at its goal; avoid = collision
// under `rule` or any agent in water. Every agent moves by MakeGridMdp(map,
// slip). Throws std::invalid_argument for kCentreDistance and kNoSwap (they
// need the geometry of CollisionModel: use the overload below).
MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents, double slip,
                        CollisionRule rule);

// The same game with prebuilt local MDPs (one per agent, map.rows * map.cols
// states each, e.g. calibrated from a simulator) and any collision model.
// Throws std::invalid_argument when the MDP count or sizes do not match, or a
// kCentreDistance model lacks a finite, non-negative radius per agent, positive
// cell sizes or a finite, non-negative min_separation (kCentreDistance, kNoSwap).
MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents,
                        std::vector<LocalMdp> local_mdps, const CollisionModel& collision);

}  // namespace hush
