// The static layers of a map picture, drawn with gl_canvas: the terrain's
// real shapes (concave polygons through their convex pieces), the cell grid,
// the goals. Shared by the scene renderer and the heatmaps.
#pragma once

#include <vector>

#include "abstraction/cell_grid.h"
#include "render/internal/gl_canvas.h"
#include "sim/physics_world.h"

namespace hush::internal {

// The outline of a shape in pixels (a circle by CirclePoints).
std::vector<Pixel> ShapeOutline(const Shape& shape, const MapTransform& map);

// Fills a shape: a polygon by its ConvexDecomposition pieces, a box, a circle.
void FillShape(const Shape& shape, const MapTransform& map, Rgb colour, double alpha = 1.0);

// Grass over the bounds, then every terrain shape in its colour with a
// darker edge.
void DrawTerrain(const Box& bounds, const std::vector<TerrainSpec>& terrain,
                 const MapTransform& map);

// The lines between cells, thin and translucent dark.
void DrawGridLines(const CellGrid& grid, const MapTransform& map);

// goals[i], robot i's goal region: a translucent fill and a solid edge in
// RobotColour(i), and a flag of that colour at its centre (the mean of a
// polygon's vertices), which nothing else on a map is drawn as.
void DrawGoals(const std::vector<Shape>& goals, const MapTransform& map);

// A flag `height` px tall standing on `foot`: a dark pole and a pennant of
// `colour` to its right (the goal marker, and its legend swatch).
void DrawFlag(Pixel foot, double height, Rgb colour);

// The colour of a terrain kind.
Rgb TerrainColour(TerrainKind kind);

}  // namespace hush::internal
