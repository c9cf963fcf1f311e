#include "abstraction/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hush {

int CellGrid::CellOf(Vec2 point) const {
  const double col = std::floor((point.x - bounds.min.x) / cell_width());
  const double row = std::floor((bounds.max.y - point.y) / cell_height());
  const int c = static_cast<int>(std::clamp(col, 0.0, static_cast<double>(cols - 1)));
  const int r = static_cast<int>(std::clamp(row, 0.0, static_cast<double>(rows - 1)));
  return r * cols + c;
}

Vec2 CellGrid::Centre(int cell) const {
  const int r = cell / cols, c = cell % cols;
  return {bounds.min.x + (c + 0.5) * cell_width(), bounds.max.y - (r + 0.5) * cell_height()};
}

Box CellGrid::CellBox(int cell) const {
  const int r = cell / cols, c = cell % cols;
  const double w = cell_width(), h = cell_height();
  return {{bounds.min.x + c * w, bounds.max.y - (r + 1) * h},
          {bounds.min.x + (c + 1) * w, bounds.max.y - r * h}};
}

void CheckCellGrid(const CellGrid& grid) {
  if (auto problem = ValidateBox(grid.bounds)) {
    throw std::invalid_argument("cell grid bounds: " + *problem);
  }
  if (grid.rows < 1 || grid.cols < 1) {
    throw std::invalid_argument("cell grid: rows and cols must be >= 1");
  }
}

int NearestAround(const CellGrid& grid, const GridMap& map, int cell, Vec2 point,
                  bool (*accept)(Terrain)) {
  const int row = cell / grid.cols, col = cell % grid.cols;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int r = std::max(0, row - 1); r <= std::min(grid.rows - 1, row + 1); ++r) {
    for (int c = std::max(0, col - 1); c <= std::min(grid.cols - 1, col + 1); ++c) {
      const int next = r * grid.cols + c;
      if (next == cell || !accept(map.terrain[next])) continue;
      // `point` lies outside the neighbour: its boundary distance is its distance.
      const double distance = BoundaryDistance(grid.CellBox(next), point);
      if (distance < best_distance) {
        best = next;
        best_distance = distance;
      }
    }
  }
  return best;
}

int ObservedCell(const CellGrid& grid, const GridMap& map, Vec2 pose) {
  const int cell = grid.CellOf(pose);
  if (map.terrain[cell] != Terrain::kMountain) return cell;
  const int other =
      NearestAround(grid, map, cell, pose, [](Terrain t) { return t != Terrain::kMountain; });
  return other >= 0 ? other : cell;
}

}  // namespace hush
