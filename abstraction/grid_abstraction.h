// The bridge from a world file to the grid Markov game: terrain and agents
// from WorldSpec's grid section, the slip model, the collision rule, and the
// semantic checks a world must pass (starts and goals on free cells, each goal
// reachable, the joint target reachable).
#pragma once

#include <vector>

#include "planning/gridworld.h"
#include "planning/markov_game.h"
#include "planning/reach_avoid.h"
#include "sim/world_spec.h"

namespace hush {

struct GridProblem {
  GridMap map;
  std::vector<GridAgent> agents;
  CollisionRule collision = CollisionRule::kSameCell;
  MarkovGame game;
  ReachAvoidAnalysis analysis;
};

// Throws WorldError naming the world file and line of what is inconsistent.
GridProblem BuildGridProblem(const WorldSpec& world);

}  // namespace hush
