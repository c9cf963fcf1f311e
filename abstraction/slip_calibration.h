// Slip calibration: the local transition function of a robot on a cell grid,
// measured in Box2D. For every free cell and every valid local action (right,
// up, left, down, stay) the robot's waypoint controller runs K trials, alone
// in a world with the terrain and the world's disturbances. A trial starts as
// a closed-loop epoch starts, from what the epoch before left the robot
// with: it is the second of two epochs. The first runs from rest at the
// centre of an entry of the cell, drawn uniformly from the free cells with a
// valid move into it and the cell itself (its stay), toward the cell's
// centre; when that epoch ends elsewhere or in water it is drawn again, up
// to kEntryAttempts times, and the trial then starts at rest at the centre.
// The second epoch heads for the centre of a cell drawn from the action's
// row of MakeGridMdp(map, grid_slip) (DrawTargetCell, physics_slip.h: the
// action's destination when grid_slip is 0), as the closed loop does; the
// cells the robot ends in (ObservedCell) give the empirical T(s, a, .).
//
// What the other rows mean, so that the calibrated MDP compares with
// MakeGridMdp (planning/gridworld.h):
//  - an invalid action (off the map or into a mountain) is the uniform
//    mixture of the cell's valid rows. MakeGridMdp spreads an invalid action
//    uniformly over the valid destinations, and that is exactly the uniform
//    mixture of its valid rows; the closed loop executes an invalid action as
//    a uniformly drawn valid one (closed_loop.h), so this row is also what the
//    physics does;
//  - mountain cells keep every action as a self loop (as in MakeGridMdp);
//  - water cells too: the robot is lost there (the game's avoid set).
// A trial in which the robot's centre enters water in its second epoch ends
// there, in the water cell of the entry point: the entry's cell when it is
// classified water, else the water cell among the 8 around it nearest to the
// point, else (no water cell near) the entry's observed cell; `water_entries`
// counts them all.
//
// Random streams: the trials of (cell, action) draw, one after the other,
// from RandomStream::For(seed, cell * 5 + action) (entries, targets and the
// disturbances of both epochs). Batches run in parallel (planning's
// ParallelFor), each writing its own slot, so the result is the same
// whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "abstraction/cell_grid.h"
#include "planning/gridworld.h"
#include "planning/markov_game.h"
#include "sim/physics_world.h"

namespace hush {

// The decision epoch (s) of robots on `grid`: the largest over the robots of
// WaypointController::MinimumEpoch for a move of one cell (its longer side)
// plus the disturbances' slip_distance, so that a robot also lands on a
// slipped target. Throws std::invalid_argument without robots.
double DecisionEpoch(const CellGrid& grid, const PhysicsSpec& physics);

// First epochs drawn per trial before it starts at rest at the cell's centre.
inline constexpr int kEntryAttempts = 8;

struct CalibrationOptions {
  int trials = 200;             // K: trials per (cell, valid action), >= 1
  double epoch_duration = 0.0;  // s per epoch; 0: DecisionEpoch(grid, physics)
  std::uint64_t seed = 1;       // names the trials' random streams (see above)
  int threads = 0;              // 0: all hardware threads; the result does not depend on it
  double grid_slip = 0.0;       // the physics' grid slip (PhysicsGridSlip), in [0, 1)
  // Called after each (cell, action) row with the rows done and their total,
  // from the worker threads (it must be thread-safe); may be empty.
  std::function<void(long long done, long long total)> progress = {};
};

struct CellCount {
  int cell = 0;   // where trials ended
  int count = 0;  // how many
};

struct SlipCalibration {
  LocalMdp mdp;               // the calibrated T(s, a, .), cells x 5 actions
  int trials = 0;             // K
  double epoch_duration = 0;  // s, the epoch the trials ran
  // Per row cell * 5 + action: where its K trials ended, sorted by cell;
  // empty for rows not run (mountain and water cells, invalid actions).
  std::vector<std::vector<CellCount>> counts;
  std::vector<int> water_entries;  // per row: trials that ended by entering water
};

// The calibration of K trials (`trials`, epochs of `epoch_duration` s) whose
// ends are `counts` and `water_entries` (per row cell * 5 + action, as in
// SlipCalibration; rows of terrain cells and invalid actions empty): the
// frequencies of the valid rows, the other rows as the header says. Throws
// std::invalid_argument when the sizes do not fit `map` or a valid row of a
// free cell does not count `trials` trials.
SlipCalibration CalibrationFromCounts(const GridMap& map, int trials, double epoch_duration,
                                      std::vector<std::vector<CellCount>> counts,
                                      std::vector<int> water_entries);

// Calibrates robot `robot` of `physics` (its radius, density and limits; the
// terrain, rate, iterations and disturbances of `physics`; the other robots
// and all starts are ignored) on `grid`, whose cells `map` classifies (e.g.
// ClassifyCells(grid, physics.terrain).map). Throws std::invalid_argument for
// a bad robot index, a map of another size, trials < 1, a negative epoch,
// grid_slip outside [0, 1), or a free cell at whose centre the robot cannot stand (its disc
// overlaps a mountain or its centre is in water: the message names the cell; raise the coverage
// threshold or refine the grid).
SlipCalibration CalibrateSlip(const PhysicsSpec& physics, int robot, const CellGrid& grid,
                              const GridMap& map, const CalibrationOptions& options = {});

}  // namespace hush
