#include "study/abstract.h"

#include <cstdio>
#include <stdexcept>

#include "abstraction/cell_classification.h"
#include "abstraction/cell_grid.h"

namespace hush {
namespace {

// The grid.collision of the printed file: the grid rule closest to the world's.
const char* GridCollision(AbstractionCollisionSetting collision) {
  switch (collision) {
    case AbstractionCollisionSetting::kSameCell:
      return "same_cell";
    case AbstractionCollisionSetting::kSameCellOrSwap:
      return "same_cell_or_swap";
    default:
      return "adjacent";
  }
}

// "#   0.00/0.65  ..." per row: mountain/water fractions of each cell.
std::string CoverageComments(const CellCoverage& coverage, int rows, int cols) {
  std::string text = "# coverage per cell, mountain/water, row 0 first:\n";
  char cell[32];
  for (int row = 0; row < rows; ++row) {
    text += "#";
    for (int col = 0; col < cols; ++col) {
      const int c = row * cols + col;
      std::snprintf(cell, sizeof cell, "  %.2f/%.2f", coverage.mountain[c], coverage.water[c]);
      text += cell;
    }
    text += "\n";
  }
  return text;
}

std::string Indented(const std::string& layout) {
  std::string text;
  size_t begin = 0;
  while (begin < layout.size()) {
    const size_t end = layout.find('\n', begin);
    text += "    " + layout.substr(begin, end - begin) + "\n";
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return text;
}

}  // namespace

std::string AbstractGridText(const WorldSpec& world, bool coverage) {
  const ContinuousSpec spec = ContinuousForm(world);
  const AbstractionSpec& cells = spec.abstraction;
  const CellGrid grid{spec.physics.bounds, cells.rows, cells.cols};
  CoverageOptions options;
  options.mountain_threshold = options.water_threshold = cells.coverage_threshold;
  try {
    const CellCoverage classified = ClassifyCells(grid, spec.physics.terrain, options);
    const std::vector<GridAgent> agents =
        AgentCells(grid, classified.map, spec.physics.robots, GoalRegions(spec.goals));
    char header[256];
    std::snprintf(header, sizeof header,
                  "# hush abstract %s: %d x %d cells of %g x %g m, coverage threshold %g\n",
                  world.source.string().c_str(), cells.rows, cells.cols, cells.cell.x, cells.cell.y,
                  cells.coverage_threshold);
    std::string text = header;
    if (coverage) text += CoverageComments(classified, cells.rows, cells.cols);
    text += "name: " + world.name + "\ngrid:\n  layout: |\n";
    text += Indented(FormatLayout(classified.map, agents));
    char settings[128];
    std::snprintf(settings, sizeof settings, "  slip: %.15g\n  collision: %s\n", cells.slip,
                  GridCollision(cells.collision));
    return text + settings;
  } catch (const std::invalid_argument& e) {
    throw WorldError(world.source, spec.line > 0 ? spec.line : 1,
                     std::string("the abstraction has no grid: ") + e.what());
  }
}

}  // namespace hush
