#include "render/internal/map_layers.h"

#include <algorithm>

namespace hush::internal {
namespace {

constexpr Rgb kFlagInk{20, 20, 20};

Rgb Darker(Rgb colour, double factor) {
  auto scale = [factor](std::uint8_t c) { return static_cast<std::uint8_t>(c * factor); };
  return {scale(colour.r), scale(colour.g), scale(colour.b)};
}

std::vector<Pixel> ToPixels(const std::vector<Vec2>& points, const MapTransform& map) {
  std::vector<Pixel> pixels;
  pixels.reserve(points.size());
  for (const Vec2& point : points) pixels.push_back(map.ToPixel(point));
  return pixels;
}

Vec2 ShapeCentre(const Shape& shape) {
  if (const auto* circle = std::get_if<Circle>(&shape)) return circle->center;
  if (const auto* box = std::get_if<Box>(&shape)) return 0.5 * (box->min + box->max);
  const std::vector<Vec2>& vertices = std::get<Polygon>(shape).vertices;
  Vec2 sum{0, 0};
  for (const Vec2& vertex : vertices) sum = sum + vertex;
  return (1.0 / static_cast<double>(vertices.size())) * sum;
}

}  // namespace

Rgb TerrainColour(TerrainKind kind) {
  return kind == TerrainKind::kWater ? kWaterColour : kMountainColour;
}

std::vector<Pixel> ShapeOutline(const Shape& shape, const MapTransform& map) {
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    return CirclePoints(map.ToPixel(circle->center), circle->radius * map.scale());
  }
  if (const auto* box = std::get_if<Box>(&shape)) return ToPixels(ToPolygon(*box).vertices, map);
  return ToPixels(std::get<Polygon>(shape).vertices, map);
}

void FillShape(const Shape& shape, const MapTransform& map, Rgb colour, double alpha) {
  if (const auto* polygon = std::get_if<Polygon>(&shape)) {
    // Pieces do not overlap, so a translucent fill stays even.
    for (const Polygon& piece : ConvexDecomposition(*polygon)) {
      FillConvex(ToPixels(piece.vertices, map), colour, alpha);
    }
    return;
  }
  FillConvex(ShapeOutline(shape, map), colour, alpha);
}

void DrawTerrain(const Box& bounds, const std::vector<TerrainSpec>& terrain,
                 const MapTransform& map) {
  FillShape(bounds, map, kGrassColour);
  for (const TerrainSpec& item : terrain) {
    const Rgb colour = TerrainColour(item.kind);
    FillShape(item.shape, map, colour);
    StrokePath(ShapeOutline(item.shape, map), true, std::max(1.0, map.scale() * 0.02),
               Darker(colour, 0.7));
  }
}

void DrawGridLines(const CellGrid& grid, const MapTransform& map) {
  const double width = std::max(1.0, map.scale() * 0.008);
  for (int col = 0; col <= grid.cols; ++col) {
    const double x = grid.bounds.min.x + col * grid.cell_width();
    StrokePath({map.ToPixel({x, grid.bounds.min.y}), map.ToPixel({x, grid.bounds.max.y})}, false,
               width, Rgb{0, 0, 0}, 0.3);
  }
  for (int row = 0; row <= grid.rows; ++row) {
    const double y = grid.bounds.min.y + row * grid.cell_height();
    StrokePath({map.ToPixel({grid.bounds.min.x, y}), map.ToPixel({grid.bounds.max.x, y})}, false,
               width, Rgb{0, 0, 0}, 0.3);
  }
}

void DrawFlag(Pixel foot, double height, Rgb colour) {
  const double width = std::max(1.5, height * 0.08);
  const Pixel top{foot.x, foot.y - height};
  const std::vector<Pixel> pennant{
      top, {top.x + height * 0.62, top.y + height * 0.25}, {top.x, top.y + height * 0.5}};
  FillConvex(pennant, colour);
  StrokePath(pennant, true, width * 0.6, kFlagInk);
  StrokePath({foot, top}, false, width, kFlagInk);
  FillDisc(foot, width * 1.2, kFlagInk);
}

void DrawGoals(const std::vector<Shape>& goals, const MapTransform& map) {
  const double flag = std::clamp(map.scale() * 0.35, 14.0, 40.0);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const Rgb colour = RobotColour(static_cast<int>(i));
    FillShape(goals[i], map, colour, 0.22);
    StrokePath(ShapeOutline(goals[i], map), true, std::max(1.5, map.scale() * 0.025), colour, 0.9);
    const Pixel centre = map.ToPixel(ShapeCentre(goals[i]));
    DrawFlag({centre.x - flag * 0.3, centre.y + flag * 0.5}, flag, colour);
  }
}

}  // namespace hush::internal
