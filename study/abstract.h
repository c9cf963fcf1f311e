// The grid the planner sees for a world (`hush abstract WORLD`), as a grid
// world file (so it round-trips through the parser): the cells classified
// by area coverage of the world's terrain, the robots' start and goal cells,
// and, with `coverage`, each cell's mountain and water fractions as comments.
#pragma once

#include <string>

#include "sim/world_file.h"

namespace hush {

// The text `hush abstract` prints for `world`; with `coverage`, also each
// cell's coverage fractions. Throws WorldError naming the
// world file when its geometry does not give a grid (e.g. a goal in a cell
// that classifies as a mountain).
std::string AbstractGridText(const WorldSpec& world, bool coverage);

}  // namespace hush
