#include "abstraction/cell_classification.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace hush {
namespace {

// A terrain shape ready for many cells: its convex pieces (polygons) and its
// bounding box.
struct PreparedShape {
  TerrainKind kind = TerrainKind::kMountain;
  const Shape* shape = nullptr;
  std::vector<Polygon> pieces;  // polygons only
  Box extent;                   // m, bounding box
};

Box ExtentOf(const Shape& shape) {
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    const Vec2 r{circle->radius, circle->radius};
    return {circle->center - r, circle->center + r};
  }
  if (const auto* box = std::get_if<Box>(&shape)) return *box;
  const std::vector<Vec2>& vertices = std::get<Polygon>(shape).vertices;
  Box extent{vertices[0], vertices[0]};
  for (Vec2 v : vertices) {
    extent.min = {std::min(extent.min.x, v.x), std::min(extent.min.y, v.y)};
    extent.max = {std::max(extent.max.x, v.x), std::max(extent.max.y, v.y)};
  }
  return extent;
}

std::vector<PreparedShape> Prepare(const std::vector<TerrainSpec>& terrain) {
  std::vector<PreparedShape> shapes;
  for (std::size_t t = 0; t < terrain.size(); ++t) {
    if (auto problem = ValidateShape(terrain[t].shape)) {
      throw std::invalid_argument("terrain " + std::to_string(t) + ": " + *problem);
    }
    PreparedShape prepared{terrain[t].kind, &terrain[t].shape, {}, ExtentOf(terrain[t].shape)};
    if (const auto* polygon = std::get_if<Polygon>(&terrain[t].shape)) {
      prepared.pieces = ConvexDecomposition(*polygon);
    }
    shapes.push_back(std::move(prepared));
  }
  return shapes;
}

bool Overlap(const Box& a, const Box& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

double AreaIn(const PreparedShape& shape, const Box& cell) {
  if (!shape.pieces.empty()) return IntersectionArea(shape.pieces, cell);
  return IntersectionArea(*shape.shape, cell);
}

// Fractions of `cell` under the mountain union and under water outside it,
// from samples at the midpoints of an n x n sub-grid.
void SampleFractions(const std::vector<const PreparedShape*>& shapes, const Box& cell, int n,
                     double& mountain, double& water) {
  long long mountain_count = 0, water_count = 0;
  const double w = (cell.max.x - cell.min.x) / n, h = (cell.max.y - cell.min.y) / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vec2 point{cell.min.x + (i + 0.5) * w, cell.min.y + (j + 0.5) * h};
      bool in_mountain = false, in_water = false;
      for (const PreparedShape* shape : shapes) {
        if (!Contains(*shape->shape, point)) continue;
        (shape->kind == TerrainKind::kMountain ? in_mountain : in_water) = true;
        if (in_mountain) break;
      }
      mountain_count += in_mountain ? 1 : 0;
      water_count += (in_water && !in_mountain) ? 1 : 0;
    }
  }
  const double samples = static_cast<double>(n) * n;
  mountain = mountain_count / samples;
  water = water_count / samples;
}

void CheckOptions(const CoverageOptions& options) {
  auto fraction = [](double value) { return value > 0.0 && value <= 1.0; };
  if (!fraction(options.mountain_threshold) || !fraction(options.water_threshold)) {
    throw std::invalid_argument("coverage thresholds must lie in (0, 1]");
  }
  if (options.samples_per_side < 1) {
    throw std::invalid_argument("coverage samples_per_side must be >= 1");
  }
}

std::string CellName(const CellGrid& grid, int cell) {
  return "cell (row " + std::to_string(cell / grid.cols) + ", col " +
         std::to_string(cell % grid.cols) + ")";
}

std::string PointName(Vec2 point) {
  char text[64];
  std::snprintf(text, sizeof text, "(%g, %g)", point.x, point.y);
  return text;
}

// The cell of `point`, which must lie inside the bounds and in a free cell.
int FreeCellAt(const CellGrid& grid, const GridMap& map, Vec2 point, const std::string& what) {
  const Box& b = grid.bounds;
  if (!(point.x >= b.min.x && point.x <= b.max.x && point.y >= b.min.y && point.y <= b.max.y)) {
    throw std::invalid_argument(what + " " + PointName(point) + " lies outside the grid");
  }
  const int cell = grid.CellOf(point);
  const Terrain terrain = map.terrain[cell];
  if (terrain != Terrain::kFree) {
    throw std::invalid_argument(what + " " + PointName(point) + " lies in " + CellName(grid, cell) +
                                ", which is " +
                                (terrain == Terrain::kMountain ? "a mountain" : "water"));
  }
  return cell;
}

}  // namespace

CellCoverage ClassifyCells(const CellGrid& grid, const std::vector<TerrainSpec>& terrain,
                           const CoverageOptions& options) {
  CheckCellGrid(grid);
  CheckOptions(options);
  const std::vector<PreparedShape> shapes = Prepare(terrain);
  const int cells = grid.cell_count();
  CellCoverage coverage{GridMap{grid.rows, grid.cols, std::vector<Terrain>(cells, Terrain::kFree)},
                        std::vector<double>(cells, 0.0), std::vector<double>(cells, 0.0)};
  std::vector<const PreparedShape*> meeting;
  std::vector<double> areas;
  for (int cell = 0; cell < cells; ++cell) {
    // The shapes that cover part of the cell, with their exact areas in it.
    const Box box = grid.CellBox(cell);
    const double cell_area = Area(box);
    meeting.clear();
    areas.clear();
    for (const PreparedShape& shape : shapes) {
      if (!Overlap(shape.extent, box)) continue;
      const double area = AreaIn(shape, box);
      if (!(area > 0.0)) continue;
      meeting.push_back(&shape);
      areas.push_back(area);
    }
    // One shape: exact; several: sampled, so that overlaps count once.
    double& mountain = coverage.mountain[cell];
    double& water = coverage.water[cell];
    if (meeting.size() == 1) {
      const double fraction = std::min(1.0, areas[0] / cell_area);
      (meeting[0]->kind == TerrainKind::kMountain ? mountain : water) = fraction;
    } else if (meeting.size() > 1) {
      SampleFractions(meeting, box, options.samples_per_side, mountain, water);
    }
    Terrain& kind = coverage.map.terrain[cell];
    if (mountain >= options.mountain_threshold) {
      kind = Terrain::kMountain;
    } else if (water >= options.water_threshold) {
      kind = Terrain::kWater;
    }
  }
  return coverage;
}

int StartCell(const CellGrid& grid, const GridMap& map, Vec2 start) {
  return FreeCellAt(grid, map, start, "start");
}

std::vector<GoalRegion> GoalRegions(const std::vector<Shape>& goals) {
  std::vector<GoalRegion> regions;
  for (const Shape& goal : goals) {
    if (const Box* box = std::get_if<Box>(&goal)) {
      regions.emplace_back(*box);
    } else if (const Circle* circle = std::get_if<Circle>(&goal)) {
      regions.emplace_back(*circle);
    } else {
      throw std::invalid_argument("a goal region is a box or a circle, not a polygon");
    }
  }
  return regions;
}

Vec2 GoalCentre(const GoalRegion& goal) {
  return std::holds_alternative<Circle>(goal)
             ? std::get<Circle>(goal).center
             : 0.5 * (std::get<Box>(goal).min + std::get<Box>(goal).max);
}

int GoalCell(const CellGrid& grid, const GridMap& map, const GoalRegion& goal) {
  return FreeCellAt(grid, map, GoalCentre(goal), "goal region centre");
}

std::vector<GridAgent> AgentCells(const CellGrid& grid, const GridMap& map,
                                  const std::vector<RobotSpec>& robots,
                                  const std::vector<GoalRegion>& goals) {
  if (robots.size() != goals.size()) {
    throw std::invalid_argument("AgentCells: one goal region per robot needed");
  }
  std::vector<GridAgent> agents;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string who = "robot " + std::to_string(i) + " ('" + robots[i].name + "'): ";
    try {
      const int start = StartCell(grid, map, robots[i].start);
      const int goal = GoalCell(grid, map, goals[i]);
      agents.push_back(
          {{start / grid.cols, start % grid.cols}, {goal / grid.cols, goal % grid.cols}});
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(who + error.what());
    }
  }
  return agents;
}

CollisionModel PhysicalCollisions(const CellGrid& grid, const PhysicsSpec& physics,
                                  CollisionRule rule) {
  CollisionModel model{.rule = rule,
                       .cell_width = grid.cell_width(),
                       .cell_height = grid.cell_height(),
                       .radius = {},
                       .min_separation = physics.min_separation};
  for (const RobotSpec& robot : physics.robots) model.radius.push_back(robot.radius);
  return model;
}

std::string FormatLayout(const GridMap& map, const std::vector<GridAgent>& agents) {
  const int cells = map.rows * map.cols;
  std::vector<std::string> tokens;
  for (Terrain t : map.terrain) {
    tokens.emplace_back(1, t == Terrain::kMountain ? 'M' : t == Terrain::kWater ? 'W' : '.');
  }
  // Markers: every start first, then every goal, each in agent order.
  std::vector<std::string> markers(cells);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const int cell = map.index(pass == 0 ? agents[i].start : agents[i].goal);
      if (map.terrain[cell] != Terrain::kFree) {
        throw std::invalid_argument(
            "agent " + std::to_string(i + 1) + "'s " + (pass == 0 ? "start" : "goal") + " (cell " +
            std::to_string(cell) + ") is not free: the layout cannot mark it");
      }
      markers[cell] += pass == 0 ? 'S' : 'G';
      markers[cell] += std::to_string(i + 1);
    }
  }
  std::size_t width = 1;
  for (int cell = 0; cell < cells; ++cell) {
    if (!markers[cell].empty()) tokens[cell] = markers[cell];
    width = std::max(width, tokens[cell].size());
  }
  std::string text;
  for (int r = 0; r < map.rows; ++r) {
    std::string line;
    for (int c = 0; c < map.cols; ++c) {
      const std::string& token = tokens[r * map.cols + c];
      line += token;
      if (c + 1 < map.cols) line += std::string(width + 1 - token.size(), ' ');
    }
    text += line + "\n";
  }
  return text;
}

}  // namespace hush
