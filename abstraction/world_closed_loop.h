// The physics closed loop of a world as every study runs it: the robots of
// the world's continuous form on the cells, game and analysis of its grid
// abstraction, with the slip the grid plans with (PhysicsGridSlip), and the
// episode settings of the world's evaluation section.
#pragma once

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "planning/policy.h"
#include "sim/world_file.h"

namespace hush {

// `policy` executed by the robots of `problem`. Keeps references to
// `problem` and `policy`, which must outlive it.
ClosedLoop MakeClosedLoop(const GridAbstraction& problem, const Policy& policy);

// One episode at a time (episodes 1), the world's episode length
// (evaluation.max_steps), seed (evaluation.seed) and believed end, the
// abstraction's decision epoch; all threads.
ClosedLoopOptions ClosedLoopOptionsFromWorld(const WorldSpec& world,
                                             const GridAbstraction& problem);

}  // namespace hush
