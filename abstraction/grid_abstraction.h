// The bridge from a world file to the grid Markov game: terrain and agents
// from WorldSpec's grid section, the slip model, the collision rule, and the
// semantic checks a world must pass (starts and goals on free cells, each goal
// reachable, the joint target reachable).
#pragma once

#include <vector>

#include "planning/gridworld.h"
#include "planning/markov_game.h"
#include "planning/reach_avoid.h"
#include "sim/world_file.h"

namespace hush {

struct GridAbstraction {
  GridMap map;
  std::vector<GridAgent> agents;
  CollisionRule collision = CollisionRule::kSameCell;
  MarkovGame game;
  ReachAvoidAnalysis analysis;
};

struct GridAbstractionOptions {
  // Bytes the synthesis may use: a world whose estimate (EstimateSynthesisBytes)
  // is larger is refused before its game is built. 0: DefaultMemoryLimit().
  double memory_limit = 0.0;
};

// The peak memory of the synthesis on the world's grid game, in bytes
// (EstimatePeakBytes of planning/memory_estimate.h, with the transient joint
// states bounded by the ways to place the agents on distinct free cells and
// the multi-start settings of the world; starts run on `threads` threads,
// 0: all hardware threads, as the commands' default).
double EstimateSynthesisBytes(const WorldSpec& world, int threads = 0);

// Throws WorldError naming the world file and line of what is inconsistent,
// and of a game too large for the memory limit or for 32-bit indices.
GridAbstraction BuildGridAbstraction(const WorldSpec& world,
                                     const GridAbstractionOptions& options = {});

}  // namespace hush
