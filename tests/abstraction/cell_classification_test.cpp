#include "abstraction/cell_classification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/world_file.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// 2 rows x 3 cols of 1 m cells over [0, 3] x [0, 2]. Cell 4 is row 1, col 1:
// the box [1, 2] x [0, 1].
const CellGrid kGrid{{{0, 0}, {3, 2}}, 2, 3};
constexpr int kMiddleBottom = 1 * 3 + 1;

// A right triangle with legs of length L along the bottom and left sides of
// cell 4 from its lower left corner. Inside the cell it covers L^2 / 2 for
// L <= 1 and 1 - (2 - L)^2 / 2 for 1 <= L <= 2 (it then spills into cells 1
// and 5): the L for a fraction f.
Polygon CornerTriangle(double fraction) {
  const double leg =
      fraction <= 0.5 ? std::sqrt(2.0 * fraction) : 2.0 - std::sqrt(2.0 * (1.0 - fraction));
  return Polygon{{{1, 0}, {1 + leg, 0}, {1, leg}}};
}

// A circle on cell 4's centre covering `fraction` of it (r < 0.5 m: inside).
Circle CentreCircle(double fraction) {
  return Circle{{1.5, 0.5}, std::sqrt(fraction / std::numbers::pi)};
}

TEST(ClassifyCells, TriangleCoveringSixtyPercentIsAMountainFortyPercentIsNot) {
  for (const auto& [fraction, expected] :
       {std::pair{0.6, Terrain::kMountain}, std::pair{0.4, Terrain::kFree}}) {
    const CellCoverage coverage =
        ClassifyCells(kGrid, {{TerrainKind::kMountain, CornerTriangle(fraction)}});
    EXPECT_NEAR(coverage.mountain[kMiddleBottom], fraction, 1e-12);
    EXPECT_EQ(coverage.water[kMiddleBottom], 0.0);
    EXPECT_EQ(coverage.map.terrain[kMiddleBottom], expected) << fraction;
  }
  // The 0.6 triangle (L = 1.106 m) spills a sliver into cell 5: free.
  const CellCoverage spill = ClassifyCells(kGrid, {{TerrainKind::kMountain, CornerTriangle(0.6)}});
  EXPECT_GT(spill.mountain[5], 0.0);
  EXPECT_LT(spill.mountain[5], 0.01);
  EXPECT_EQ(spill.map.terrain[5], Terrain::kFree);
}

TEST(ClassifyCells, WaterCircleBySixtyAndFortyPercent) {
  for (const auto& [fraction, expected] :
       {std::pair{0.6, Terrain::kWater}, std::pair{0.4, Terrain::kFree}}) {
    const CellCoverage coverage =
        ClassifyCells(kGrid, {{TerrainKind::kWater, CentreCircle(fraction)}});
    EXPECT_NEAR(coverage.water[kMiddleBottom], fraction, 1e-9);
    EXPECT_EQ(coverage.mountain[kMiddleBottom], 0.0);
    EXPECT_EQ(coverage.map.terrain[kMiddleBottom], expected) << fraction;
  }
  // The 40% circle covers the cell's centre, yet the cell is free: coverage,
  // not the centre point, decides.
  EXPECT_TRUE(Contains(CentreCircle(0.4), kGrid.Centre(kMiddleBottom)));
}

TEST(ClassifyCells, ThresholdIsInclusiveAndConfigurable) {
  const std::vector<TerrainSpec> terrain = {{TerrainKind::kMountain, Box{{1, 0}, {1.5, 1}}}};
  EXPECT_EQ(ClassifyCells(kGrid, terrain).map.terrain[kMiddleBottom], Terrain::kMountain);
  const CellCoverage strict = ClassifyCells(kGrid, terrain, {.mountain_threshold = 0.6});
  EXPECT_EQ(strict.map.terrain[kMiddleBottom], Terrain::kFree);
}

TEST(ClassifyCells, OverlappingShapesOfOneKindCountOnce) {
  // Two identical 40% boxes and a third one inside them: 40%, not 120%.
  const Box strip{{1, 0}, {1.4, 1}};
  const CellCoverage coverage =
      ClassifyCells(kGrid, {{TerrainKind::kMountain, strip},
                            {TerrainKind::kMountain, strip},
                            {TerrainKind::kMountain, Box{{1, 0}, {1.2, 1}}}});
  EXPECT_NEAR(coverage.mountain[kMiddleBottom], 0.4, 1.0 / 64);
  EXPECT_EQ(coverage.map.terrain[kMiddleBottom], Terrain::kFree);
  // Two disjoint 30% strips add up: 60%.
  const CellCoverage apart =
      ClassifyCells(kGrid, {{TerrainKind::kMountain, Box{{1, 0}, {1.3, 1}}},
                            {TerrainKind::kMountain, Box{{1.7, 0}, {2, 1}}}});
  EXPECT_NEAR(apart.mountain[kMiddleBottom], 0.6, 1.0 / 64);
  EXPECT_EQ(apart.map.terrain[kMiddleBottom], Terrain::kMountain);
}

TEST(ClassifyCells, MountainWinsOverWaterWhereTheyOverlap) {
  // Water over the whole cell, a mountain over its left 40%: water 60%.
  const CellCoverage coverage =
      ClassifyCells(kGrid, {{TerrainKind::kWater, Box{{1, 0}, {2, 1}}},
                            {TerrainKind::kMountain, Box{{0.5, 0}, {1.4, 1}}}});
  EXPECT_NEAR(coverage.mountain[kMiddleBottom], 0.4, 1.0 / 64);
  EXPECT_NEAR(coverage.water[kMiddleBottom], 0.6, 1.0 / 64);
  EXPECT_EQ(coverage.map.terrain[kMiddleBottom], Terrain::kWater);
  // The mountain alone covers half of cell 3: exact there.
  EXPECT_DOUBLE_EQ(coverage.mountain[3], 0.5);
  EXPECT_EQ(coverage.map.terrain[3], Terrain::kMountain);
}

TEST(ClassifyCells, RejectsBadInput) {
  EXPECT_THROW(ClassifyCells(kGrid, {{TerrainKind::kMountain, Circle{{1, 1}, -1}}}),
               std::invalid_argument);
  EXPECT_THROW(ClassifyCells(kGrid, {}, {.mountain_threshold = 0.0}), std::invalid_argument);
  EXPECT_THROW(ClassifyCells(kGrid, {}, {.samples_per_side = 0}), std::invalid_argument);
  EXPECT_THROW(ClassifyCells(CellGrid{{{0, 0}, {1, 1}}, 0, 1}, {}), std::invalid_argument);
}

TEST(StartAndGoalCells, CentresOfRegionsAndChecksThatTheCellIsFree) {
  const CellCoverage coverage =
      ClassifyCells(kGrid, {{TerrainKind::kMountain, Box{{2, 1}, {3, 2}}}});  // cell 2
  const GridMap& map = coverage.map;
  EXPECT_EQ(StartCell(kGrid, map, {0.3, 1.8}), 0);
  EXPECT_EQ(GoalCell(kGrid, map, Box{{1.0, 0.0}, {2.6, 1.2}}), kMiddleBottom);  // centre (1.8, 0.6)
  EXPECT_EQ(GoalCell(kGrid, map, Circle{{0.5, 0.5}, 2.0}), 3);
  EXPECT_THROW(GoalCell(kGrid, map, Circle{{2.5, 1.5}, 0.2}), std::invalid_argument);
  EXPECT_THROW(StartCell(kGrid, map, {2.5, 1.5}), std::invalid_argument);
  EXPECT_THROW(StartCell(kGrid, map, {-0.5, 1.5}), std::invalid_argument);
  RobotSpec robot;
  robot.start = {0.5, 0.5};
  const std::vector<GridAgent> agents = AgentCells(kGrid, map, {robot}, {Circle{{1.5, 1.5}, 0.3}});
  ASSERT_EQ(agents.size(), 1u);
  EXPECT_EQ(map.index(agents[0].start), 3);
  EXPECT_EQ(map.index(agents[0].goal), 1);
  EXPECT_THROW(AgentCells(kGrid, map, {robot}, {}), std::invalid_argument);
}

TEST(PhysicalCollisions, TakesTheGeometryOfTheGridAndTheRobots) {
  PhysicsSpec physics;
  physics.min_separation = 0.15;
  RobotSpec small, large;
  small.radius = 0.2;
  large.radius = 0.4;
  physics.robots = {small, large};
  const CellGrid grid{{{0, 0}, {6, 2}}, 2, 4};  // 1.5 m x 1 m cells
  const CollisionModel model = PhysicalCollisions(grid, physics);
  EXPECT_EQ(model.rule, CollisionRule::kCentreDistance);
  EXPECT_DOUBLE_EQ(model.cell_width, 1.5);
  EXPECT_DOUBLE_EQ(model.cell_height, 1.0);
  EXPECT_EQ(model.radius, (std::vector<double>{0.2, 0.4}));
  EXPECT_DOUBLE_EQ(model.min_separation, 0.15);
}

TEST(FormatLayout, RoundTripsAsAGridWorld) {
  // 3 x 4 cells of 1 m: a mountain, two water shapes and two robots.
  const CellGrid grid{{{0, 0}, {4, 3}}, 3, 4};
  const CellCoverage coverage =
      ClassifyCells(grid, {{TerrainKind::kMountain, Box{{1, 1}, {2, 2}}},
                           {TerrainKind::kWater, Circle{{3.5, 2.5}, 0.45}},
                           {TerrainKind::kWater, Box{{0, 2}, {1, 2.7}}}});
  const std::vector<GridAgent> agents = {{{2, 0}, {0, 2}}, {{2, 3}, {2, 0}}};
  const std::string layout = FormatLayout(coverage.map, agents);
  EXPECT_EQ(layout,
            "W    .    G1   W\n"
            ".    M    .    .\n"
            "S1G2 .    .    S2\n");
  // Parsed back by the world-file reader, it is the same grid.
  testing::TempDir dir;
  std::string yaml = "name: round_trip\ngrid:\n  layout: |\n";
  for (std::size_t start = 0; start < layout.size();) {
    const std::size_t end = layout.find('\n', start);
    yaml += "    " + layout.substr(start, end - start) + "\n";
    start = end + 1;
  }
  const WorldSpec world = LoadWorld(dir.Write("round_trip.yaml", yaml));
  const GridAbstraction problem = BuildGridAbstraction(world);
  EXPECT_EQ(problem.map.rows, 3);
  EXPECT_EQ(problem.map.cols, 4);
  EXPECT_EQ(problem.map.terrain, coverage.map.terrain);
  ASSERT_EQ(problem.agents.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(problem.map.index(problem.agents[i].start), coverage.map.index(agents[i].start));
    EXPECT_EQ(problem.map.index(problem.agents[i].goal), coverage.map.index(agents[i].goal));
  }
}

TEST(FormatLayout, RefusesAMarkerOnTerrain) {
  const GridMap map{1, 2, {Terrain::kFree, Terrain::kWater}};
  EXPECT_THROW(FormatLayout(map, {{{0, 0}, {0, 1}}}), std::invalid_argument);
}

}  // namespace
}  // namespace hush
