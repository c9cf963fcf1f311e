// Plane geometry of continuous worlds, in metres: points, polygons, axis-aligned
// boxes and circles; the validation the world-file parser calls; convex
// decomposition (Box2D takes convex polygons of at most 8 vertices); and the
// area of a shape inside an axis-aligned rectangle, which the abstraction uses
// to classify grid cells by coverage. No Box2D types appear here.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hush {

// A point or a vector in the plane (m, or m/s for velocities). x to the right, y up.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

constexpr double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z component of the 3D cross product: > 0 when b is counter-clockwise of a.
constexpr double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Length(Vec2 a) { return std::sqrt(Dot(a, a)); }
inline double Distance(Vec2 a, Vec2 b) { return Length(a - b); }

// A simple polygon: vertices in order, either orientation, the closing edge
// implicit (last -> first). Concave polygons are allowed; holes are not.
struct Polygon {
  std::vector<Vec2> vertices;  // m
};

// An axis-aligned rectangle [min.x, max.x] x [min.y, max.y].
struct Box {
  Vec2 min;  // m, lower-left corner
  Vec2 max;  // m, upper-right corner
};

struct Circle {
  Vec2 center;          // m
  double radius = 0.0;  // m
};

// A terrain shape of a world file.
using Shape = std::variant<Polygon, Box, Circle>;

// --- Validation: std::nullopt when valid, otherwise the reason in words,
// naming vertices by their 0-based index (the parser prefixes file:line).

// Rejects non-finite coordinates, fewer than 3 vertices, coinciding vertices,
// crossing or overlapping edges (self-intersection, O(n^2) segment tests) and
// zero area.
std::optional<std::string> ValidatePolygon(const Polygon& polygon);
// Rejects non-finite coordinates and min >= max on either axis.
std::optional<std::string> ValidateBox(const Box& box);
// Rejects a non-finite centre or radius and radius <= 0.
std::optional<std::string> ValidateCircle(const Circle& circle);
// Dispatches to the three above.
std::optional<std::string> ValidateShape(const Shape& shape);

// --- Measures and predicates. Polygon functions expect a valid polygon.

// Shoelace area: > 0 for counter-clockwise vertices, < 0 for clockwise.
double SignedArea(const Polygon& polygon);
double Area(const Polygon& polygon);  // m^2, |SignedArea|
double Area(const Box& box);
double Area(const Circle& circle);
double Area(const Shape& shape);

// The same polygon with counter-clockwise vertices (reversed if clockwise).
Polygon CounterClockwise(Polygon polygon);

// True when every turn is a left turn or straight (counter-clockwise convex);
// `tolerance` is the allowed relative sine of a right turn.
bool IsConvex(const Polygon& polygon, double tolerance = 1e-9);

// Whether `point` lies inside. Points exactly on the boundary may go either way.
bool Contains(const Polygon& polygon, Vec2 point);  // crossing-number test
bool Contains(const Box& box, Vec2 point);
bool Contains(const Circle& circle, Vec2 point);
bool Contains(const Shape& shape, Vec2 point);

// Distance from `point` to the boundary of the shape (m, >= 0, whether the
// point is inside or outside).
double BoundaryDistance(const Polygon& polygon, Vec2 point);
double BoundaryDistance(const Box& box, Vec2 point);
double BoundaryDistance(const Circle& circle, Vec2 point);
double BoundaryDistance(const Shape& shape, Vec2 point);

// The polygon of a box, counter-clockwise from its lower-left corner.
Polygon ToPolygon(const Box& box);

// --- Convex decomposition.

// Splits a valid polygon into convex, counter-clockwise pieces of at most
// `max_vertices` (>= 3) vertices each, with no collinear vertex, whose union
// is the polygon and whose areas sum to its area: ear clipping into
// triangles, then Hertel-Mehlhorn merging of adjacent pieces while the union
// stays convex and small enough. Throws std::invalid_argument on an invalid
// polygon or max_vertices < 3.
std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices = 8);

// --- Area inside an axis-aligned rectangle (m^2).

// Exact: Sutherland-Hodgman clipping of a convex polygon (any orientation)
// by the rectangle. Precondition: `convex` is convex.
double ConvexIntersectionArea(const Polygon& convex, const Box& rectangle);
// Exact: the sum over the convex pieces of the polygon (ConvexDecomposition;
// pass the pieces to the overload below to decompose once for many cells).
double IntersectionArea(const Polygon& polygon, const Box& rectangle);
double IntersectionArea(const std::vector<Polygon>& convex_pieces, const Box& rectangle);
double IntersectionArea(const Box& box, const Box& rectangle);
// Exact: integrates the chord length of the circle over the rectangle's
// x-range, piecewise in closed form.
double IntersectionArea(const Circle& circle, const Box& rectangle);
double IntersectionArea(const Shape& shape, const Box& rectangle);

}  // namespace hush
