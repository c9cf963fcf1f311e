// Cell classification of a continuous world by AREA COVERAGE: the fraction of
// each cell covered by mountains and by water decides its Terrain, not the
// terrain at its centre. Also the robots' start and goal cells, and the grid
// as the text of a world file's `grid.layout`.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "abstraction/cell_grid.h"
#include "planning/gridworld.h"
#include "sim/physics_world.h"

namespace hush {

struct CoverageOptions {
  double mountain_threshold = 0.5;  // fraction of a cell's area: mountain at or above it
  double water_threshold = 0.5;     // fraction: water at or above it (when not a mountain)
  int samples_per_side = 64;        // sample points per cell side where shapes overlap (>= 1)
};

// Per cell, the fractions of its area (in [0, 1]) under terrain and the
// resulting classification. Overlaps are counted once and mountain wins:
// `mountain` is the fraction under the union of the mountain shapes, `water`
// the fraction under the union of the water shapes outside every mountain,
// so mountain + water <= 1. A cell met by one shape gets its exact area
// (IntersectionArea on the shape's convex pieces). A cell met by two or more
// shapes (of either kind) is sampled at samples_per_side^2 midpoints of a
// regular sub-grid, whether the shapes overlap or not; the error of a
// fraction is then of the order of (number of shape edges crossing the cell)
// / samples_per_side, e.g. below 0.02 for one straight edge at 64.
// Classification: mountain when mountain >= mountain_threshold, else water
// when water >= water_threshold, else free.
struct CellCoverage {
  GridMap map;
  std::vector<double> mountain;  // per cell
  std::vector<double> water;     // per cell
};

// Throws std::invalid_argument for an invalid grid (CheckCellGrid), an
// invalid shape (ValidateShape, naming the terrain index), thresholds outside
// (0, 1] or samples_per_side < 1.
CellCoverage ClassifyCells(const CellGrid& grid, const std::vector<TerrainSpec>& terrain,
                           const CoverageOptions& options = {});

// A robot's goal region (m).
using GoalRegion = std::variant<Box, Circle>;

// The goal regions of a world file's goal shapes (each a Box or a Circle;
// throws std::invalid_argument for a polygon).
std::vector<GoalRegion> GoalRegions(const std::vector<Shape>& goals);

// The centre of a goal region: the box's middle or the circle's centre.
Vec2 GoalCentre(const GoalRegion& goal);

// The cell of a robot's start (its centre, CellGrid::CellOf), and the goal
// cell of a region: the cell containing the region's centre. Throw
// std::invalid_argument, naming the point and the cell, when that cell is
// not free or the point lies outside the grid's bounds.
int StartCell(const CellGrid& grid, const GridMap& map, Vec2 start);
int GoalCell(const CellGrid& grid, const GridMap& map, const GoalRegion& goal);

// Start and goal cells of every robot; goals[i] is robot i's goal region.
// Throws std::invalid_argument as above, or when the counts differ.
std::vector<GridAgent> AgentCells(const CellGrid& grid, const GridMap& map,
                                  const std::vector<RobotSpec>& robots,
                                  const std::vector<GoalRegion>& goals);

// The grid collision model with the geometry of the world: `rule` (a
// geometric one, kCentreDistance or kNoSwap, or any other) with the grid's
// cell sizes, each robot's radius and the world's min_separation
// (planning/gridworld.h). kNoSwap punishes what the physics punishes;
// kCentreDistance leaves swaps unseen (see ClosedLoopEpisode::swap_contact).
CollisionModel PhysicalCollisions(const CellGrid& grid, const PhysicsSpec& physics,
                                  CollisionRule rule = CollisionRule::kCentreDistance);

// The grid as the text a world file's `grid.layout` accepts (README "World
// files"): one line per row, row 0 first, cells `.` free, `M` mountain, `W`
// water, and a free cell holding starts or goals written as its markers
// S<k> / G<k> (agent k = index + 1, e.g. S2G1), columns padded to one width.
// Throws std::invalid_argument when a start or goal is not on a free cell
// (the layout could not show both).
std::string FormatLayout(const GridMap& map, const std::vector<GridAgent>& agents);

}  // namespace hush
