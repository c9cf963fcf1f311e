#include "abstraction/cell_grid.h"

#include <gtest/gtest.h>

namespace hush {
namespace {

// 3 rows x 4 cols over [-2, 6] x [1, 7]: cells 2 m wide, 2 m high.
const CellGrid kGrid{{{-2, 1}, {6, 7}}, 3, 4};

TEST(CellGrid, RowZeroIsAtTheTopAndCellsAreRowMajor) {
  EXPECT_DOUBLE_EQ(kGrid.cell_width(), 2.0);
  EXPECT_DOUBLE_EQ(kGrid.cell_height(), 2.0);
  EXPECT_EQ(kGrid.CellOf({-1.5, 6.5}), 0);  // top left
  EXPECT_EQ(kGrid.CellOf({5.5, 6.5}), 3);   // top right
  EXPECT_EQ(kGrid.CellOf({-1.5, 1.5}), 8);  // bottom left
  EXPECT_EQ(kGrid.CellOf({0.5, 3.5}), 1 * 4 + 1);
  const Vec2 centre = kGrid.Centre(1 * 4 + 2);  // row 1, col 2
  EXPECT_DOUBLE_EQ(centre.x, 3.0);
  EXPECT_DOUBLE_EQ(centre.y, 4.0);
  const Box box = kGrid.CellBox(2 * 4 + 3);
  EXPECT_DOUBLE_EQ(box.min.x, 4.0);
  EXPECT_DOUBLE_EQ(box.min.y, 1.0);
  EXPECT_DOUBLE_EQ(box.max.x, 6.0);
  EXPECT_DOUBLE_EQ(box.max.y, 3.0);
}

TEST(CellGrid, EveryCentreMapsBackToItsCell) {
  for (int cell = 0; cell < kGrid.cell_count(); ++cell) {
    EXPECT_EQ(kGrid.CellOf(kGrid.Centre(cell)), cell);
    const Box box = kGrid.CellBox(cell);
    EXPECT_TRUE(Contains(box, kGrid.Centre(cell)));
  }
}

TEST(CellGrid, BoundariesGoRightAndDownAndOutsidePointsClamp) {
  EXPECT_EQ(kGrid.CellOf({0.0, 6.5}), 1);      // between cols 0 and 1: the right one
  EXPECT_EQ(kGrid.CellOf({-1.5, 5.0}), 4);     // between rows 0 and 1: the lower one
  EXPECT_EQ(kGrid.CellOf({6.0, 1.0}), 11);     // outer corner: clamped into the last cell
  EXPECT_EQ(kGrid.CellOf({-2.0, 7.0}), 0);     // the other outer corner
  EXPECT_EQ(kGrid.CellOf({-50.0, 100.0}), 0);  // far outside
  EXPECT_EQ(kGrid.CellOf({50.0, 4.0}), 7);
}

TEST(CellGrid, InvalidGridsThrow) {
  EXPECT_THROW(CheckCellGrid({{{0, 0}, {1, 1}}, 0, 3}), std::invalid_argument);
  EXPECT_THROW(CheckCellGrid({{{0, 0}, {0, 1}}, 2, 3}), std::invalid_argument);
  EXPECT_NO_THROW(CheckCellGrid(kGrid));
}

TEST(ObservedCell, ARobotInAMountainCellObservesTheNearestOtherCell) {
  GridMap map{3, 4, std::vector<Terrain>(12, Terrain::kFree)};
  map.terrain[1 * 4 + 1] = Terrain::kMountain;
  map.terrain[1 * 4 + 2] = Terrain::kMountain;
  // In mountain cell (1, 1) near its left edge: (1, 0) is nearest.
  EXPECT_EQ(ObservedCell(kGrid, map, {0.2, 4.0}), 1 * 4 + 0);
  // Near its top edge: (0, 1).
  EXPECT_EQ(ObservedCell(kGrid, map, {1.0, 4.9}), 0 * 4 + 1);
  // Near its top right corner, with mountain (1, 2) to the right: the cell
  // above (0.05 m away) beats the diagonal (0, 2) (0.11 m).
  EXPECT_EQ(ObservedCell(kGrid, map, {1.9, 4.95}), 0 * 4 + 1);
  // With (0, 1) a mountain too, the diagonal (0, 2) is nearest.
  GridMap walled = map;
  walled.terrain[0 * 4 + 1] = Terrain::kMountain;
  EXPECT_EQ(ObservedCell(kGrid, walled, {1.9, 4.95}), 0 * 4 + 2);
  // Free cells are observed as they are.
  EXPECT_EQ(ObservedCell(kGrid, map, {5.0, 2.0}), 2 * 4 + 3);
}

}  // namespace
}  // namespace hush
