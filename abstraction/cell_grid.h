// CellGrid: the cells of a continuous world's grid abstraction. The cells
// tile an axis-aligned area of the world in rows x cols equal rectangles;
// the numbering is planning's (markov_game.h): cell = row * cols + col, row 0
// at the TOP (the max-y side), col 0 at the left (the min-x side).
#pragma once

#include "planning/gridworld.h"
#include "sim/geometry.h"

namespace hush {

struct CellGrid {
  Box bounds;    // m, the area the cells tile
  int rows = 0;  // cells along y; row 0 is the top row (largest y)
  int cols = 0;  // cells along x; col 0 is the left column (smallest x)

  int cell_count() const { return rows * cols; }
  double cell_width() const { return (bounds.max.x - bounds.min.x) / cols; }   // m
  double cell_height() const { return (bounds.max.y - bounds.min.y) / rows; }  // m

  // The cell containing `point` (m). Cells are half-open, [x0, x1) x (y0, y1]:
  // a point on the line between two columns belongs to the right one, on the
  // line between two rows to the lower one (the larger row index). Points on
  // or beyond the outer boundary are clamped to the nearest cell.
  int CellOf(Vec2 point) const;
  Vec2 Centre(int cell) const;  // m
  Box CellBox(int cell) const;  // m
};

// Throws std::invalid_argument when the bounds are not a valid box
// (ValidateBox) or rows or cols is below 1.
void CheckCellGrid(const CellGrid& grid);

// Among the (up to 8) cells around `cell` whose terrain `accept` approves,
// the one whose rectangle is nearest to `point` (ties: the lower index);
// -1 when there is none.
int NearestAround(const CellGrid& grid, const GridMap& map, int cell, Vec2 point,
                  bool (*accept)(Terrain));

// The cell a robot at `pose` observes itself in: grid.CellOf(pose), except
// that a robot whose centre lies in a cell classified as a mountain (possible
// when a mountain covers most but not all of a cell) observes the
// non-mountain cell among the 8 around it whose rectangle is nearest to the
// pose (ties: the lower index), or the mountain cell when all 8 are mountains
// or off the map. Slip calibration and the closed loop both use it, so the
// calibrated transitions and the executed ones agree.
int ObservedCell(const CellGrid& grid, const GridMap& map, Vec2 pose);

}  // namespace hush
