// One slip for the grid and the physics. Where a world gives the grid's slip
// (a grid world, or `abstraction.slip` of a continuous world) and no slip of
// the physics' own (physics.disturbances.slip_probability), the physics
// slips as the grid's kernel says: an epoch's waypoint is drawn from the
// row (cell, action) of MakeGridMdp(map, slip) (planning/gridworld.h), so
// with probability slip it is the centre of one of the cell's other valid
// destinations (other valid moves, stay included, uniformly), never a wall.
// With slip 0 the same draw is the plain destination, and an invalid action
// a valid destination drawn uniformly: what MakeGridMdp makes of it.
#pragma once

#include "base/random.h"
#include "planning/markov_game.h"
#include "sim/world_file.h"

namespace hush {

// The slip probability the physics applies through the epochs' waypoints:
// the world's given grid slip when its abstraction is not calibrated and its
// physics has no slip of its own (ContinuousSpec::own_slip); 0 otherwise.
double PhysicsGridSlip(const ContinuousSpec& world);

// Whether nothing random moves the robots of `world` in the physics: no
// velocity noise, no pushes, no displaced targets (slip_probability or
// slip_distance 0) and no grid slip (PhysicsGridSlip 0). A world whose
// grid has a given slip above 0 while this holds plans for slips the
// physics never makes.
bool PhysicsIsNoiseFree(const ContinuousSpec& world);

// The cell an epoch's waypoint heads for: a successor of (cell, action) in
// `targets` (e.g. MakeGridMdp(map, PhysicsGridSlip(world))) drawn with one
// Uniform() from `stream`; no draw when the row has a single successor.
int DrawTargetCell(const LocalMdp& targets, int cell, int action, RandomStream& stream);

}  // namespace hush
