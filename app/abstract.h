// `hush abstract WORLD`: prints the grid the planner sees for a world, as a
// grid world file (so it round-trips through the parser): the cells classified
// by area coverage of the world's terrain, the robots' start and goal cells,
// and, with `coverage`, each cell's mountain and water fractions as comments.
#pragma once

#include <filesystem>
#include <string>

#include "sim/world_file.h"

namespace hush {

struct AbstractOptions {
  std::filesystem::path world;
  bool coverage = false;  // also print each cell's coverage fractions
};

// The text `hush abstract` prints for `world`. Throws WorldError naming the
// world file when its geometry does not give a grid (e.g. a goal in a cell
// that classifies as a mountain).
std::string AbstractGridText(const WorldSpec& world, bool coverage);

// Runs the command: prints AbstractGridText to stdout; returns 0.
int RunAbstract(const AbstractOptions& options);

}  // namespace hush
