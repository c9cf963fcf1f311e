#include "sim/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/random.h"

namespace hush {
namespace {

constexpr double kPi = std::numbers::pi;

Polygon LShape() { return {{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}; }  // area 3

Polygon UShape() {  // 3 x 3 with a 1 x 2 notch from the top: area 7
  return {{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
}

Polygon Star(int points, double outer, double inner) {
  Polygon star;
  for (int k = 0; k < 2 * points; ++k) {
    const double angle = kPi * k / points, r = k % 2 == 0 ? outer : inner;
    star.vertices.push_back({r * std::cos(angle), r * std::sin(angle)});
  }
  return star;
}

// A base 1 high and `teeth` teeth 1 wide, 3 high, 1 apart: area teeth * 3 + (2 teeth - 1).
Polygon Comb(int teeth) {
  Polygon comb{{{0, 0}, {2.0 * teeth - 1, 0}}};
  for (int k = teeth - 1; k >= 0; --k) {
    const double right = 2.0 * k + 1, left = 2.0 * k;
    comb.vertices.push_back({right, 4});
    comb.vertices.push_back({left, 4});
    if (k > 0) {
      comb.vertices.push_back({left, 1});
      comb.vertices.push_back({left - 1, 1});
    }
  }
  return comb;
}

// Star-shaped about the origin, hence simple: random radii at jittered angles
// (consecutive angles less than pi apart).
Polygon RandomStarShaped(RandomStream& stream, int n) {
  Polygon polygon;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * (k + 0.8 * stream.Uniform()) / n;
    const double r = 0.2 + 2.0 * stream.Uniform();
    polygon.vertices.push_back({r * std::cos(angle), r * std::sin(angle)});
  }
  return polygon;
}

// An inward square spiral band, far from star-shaped.
Polygon Spiral() {
  return {{{0, 0},
           {5, 0},
           {5, 5},
           {1, 5},
           {1, 2},
           {3, 2},
           {3, 3},
           {2, 3},
           {2, 4},
           {4, 4},
           {4, 1},
           {0, 1}}};
}

void ExpectValidDecomposition(const Polygon& polygon, int max_vertices = 8) {
  const std::vector<Polygon> pieces = ConvexDecomposition(polygon, max_vertices);
  double area = 0.0;
  for (const Polygon& piece : pieces) {
    EXPECT_TRUE(IsConvex(piece)) << "piece with " << piece.vertices.size() << " vertices";
    EXPECT_GE(piece.vertices.size(), 3u);
    EXPECT_LE(piece.vertices.size(), static_cast<std::size_t>(max_vertices));
    area += Area(piece);
  }
  EXPECT_NEAR(area, Area(polygon), 1e-9 * Area(polygon));

  // Points off every boundary lie in exactly one piece iff inside the polygon.
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  for (Vec2 v : polygon.vertices) {
    lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x);
    lo_y = std::min(lo_y, v.y), hi_y = std::max(hi_y, v.y);
  }
  RandomStream stream = RandomStream::For(7, polygon.vertices.size());
  for (int sample = 0; sample < 2000; ++sample) {
    const Vec2 p{lo_x + (hi_x - lo_x) * stream.Uniform(), lo_y + (hi_y - lo_y) * stream.Uniform()};
    bool near_edge = BoundaryDistance(polygon, p) < 1e-9;
    int covering = 0;
    for (const Polygon& piece : pieces) {
      near_edge = near_edge || BoundaryDistance(piece, p) < 1e-9;
      covering += Contains(piece, p);
    }
    if (near_edge) continue;
    EXPECT_EQ(covering, Contains(polygon, p) ? 1 : 0) << "at " << p.x << ", " << p.y;
  }
}

TEST(ValidatePolygon, AcceptsSimplePolygonsOfEitherOrientation) {
  EXPECT_EQ(ValidatePolygon(LShape()), std::nullopt);
  Polygon clockwise = LShape();
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  EXPECT_EQ(ValidatePolygon(clockwise), std::nullopt);
  EXPECT_EQ(ValidatePolygon(Comb(5)), std::nullopt);
  EXPECT_EQ(ValidatePolygon(Spiral()), std::nullopt);
}

TEST(ValidatePolygon, NamesWhatIsWrong) {
  auto reason = [](const Polygon& p) { return ValidatePolygon(p).value_or("valid"); };
  EXPECT_NE(reason({{{0, 0}, {1, 0}}}).find("at least 3 vertices"), std::string::npos);
  EXPECT_NE(reason({{{0, 0}, {1, 0}, {0, NAN}}}).find("vertex 2 has a non-finite"),
            std::string::npos);
  EXPECT_NE(reason({{{0, 0}, {1, INFINITY}, {0, 1}}}).find("non-finite"), std::string::npos);
  EXPECT_NE(reason({{{0, 0}, {1, 1}, {2, 2}}}).find("zero area"), std::string::npos);
  // A symmetric bow-tie: zero signed area, but what is wrong is the crossing.
  EXPECT_NE(reason({{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}).find("self-intersecting"), std::string::npos)
      << reason({{{0, 0}, {2, 2}, {2, 0}, {0, 2}}});
  EXPECT_NE(reason({{{0, 0}, {1, 0}, {1, 1}, {1, 0}}}).find("vertices 1 and 3 coincide"),
            std::string::npos);
  // Bow tie: edges 1-2 and 3-0 cross.
  EXPECT_NE(reason({{{0, 0}, {3, 0}, {0, 1}, {1, 1}}}).find("self-intersecting: edges 1-2 and 3-0"),
            std::string::npos);
  // A vertex touching a non-adjacent edge.
  EXPECT_NE(reason({{{0, 0}, {4, 0}, {4, 2}, {2, 0}, {0, 2}}}).find("self-intersecting"),
            std::string::npos);
  // A spike folding back along its own edge.
  EXPECT_NE(reason({{{0, 0}, {4, 0}, {4, 2}, {6, 2}, {3, 2}, {0, 2}}}).find("self-intersecting"),
            std::string::npos);
}

TEST(ValidateShape, BoxesAndCircles) {
  EXPECT_EQ(ValidateShape(Box{{0, 0}, {1, 2}}), std::nullopt);
  EXPECT_NE(ValidateShape(Box{{0, 0}, {0, 2}}), std::nullopt);
  EXPECT_NE(ValidateShape(Box{{0, 0}, {1, NAN}}), std::nullopt);
  EXPECT_EQ(ValidateShape(Circle{{1, 1}, 0.5}), std::nullopt);
  EXPECT_NE(ValidateShape(Circle{{1, 1}, 0.0}), std::nullopt);
  EXPECT_NE(ValidateShape(Circle{{1, 1}, -1.0}), std::nullopt);
  EXPECT_NE(ValidateShape(Circle{{NAN, 1}, 1.0}), std::nullopt);
}

TEST(Geometry, AreaAndOrientation) {
  EXPECT_DOUBLE_EQ(SignedArea(LShape()), 3.0);
  Polygon clockwise = LShape();
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  EXPECT_DOUBLE_EQ(SignedArea(clockwise), -3.0);
  EXPECT_DOUBLE_EQ(Area(clockwise), 3.0);
  EXPECT_DOUBLE_EQ(SignedArea(CounterClockwise(clockwise)), 3.0);
  EXPECT_DOUBLE_EQ(Area(UShape()), 7.0);
  EXPECT_DOUBLE_EQ(Area(Comb(4)), 4 * 3 + 7.0);
  EXPECT_DOUBLE_EQ(Area(Shape{Box{{1, 1}, {3, 4}}}), 6.0);
  EXPECT_DOUBLE_EQ(Area(Shape{Circle{{0, 0}, 2.0}}), 4.0 * kPi);
}

TEST(Geometry, ContainsAndBoundaryDistance) {
  const Polygon l = LShape();
  EXPECT_TRUE(Contains(l, {0.5, 1.5}));
  EXPECT_TRUE(Contains(l, {1.5, 0.5}));
  EXPECT_FALSE(Contains(l, {1.5, 1.5}));  // the missing corner
  EXPECT_FALSE(Contains(l, {-0.1, 0.5}));
  EXPECT_NEAR(BoundaryDistance(l, {1.5, 1.5}), 0.5, 1e-12);
  EXPECT_NEAR(BoundaryDistance(l, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_TRUE(Contains(Shape{Circle{{1, 1}, 1}}, {1.5, 1.5}));
  EXPECT_FALSE(Contains(Shape{Circle{{1, 1}, 1}}, {1.8, 1.8}));
  EXPECT_NEAR(BoundaryDistance(Shape{Circle{{1, 1}, 1}}, {1, 3}), 1.0, 1e-12);
  EXPECT_TRUE(Contains(Shape{Box{{0, 0}, {1, 1}}}, {0.5, 0.5}));
  EXPECT_FALSE(Contains(Shape{Box{{0, 0}, {1, 1}}}, {1.5, 0.5}));
}

TEST(Geometry, IsConvex) {
  EXPECT_TRUE(IsConvex(ToPolygon(Box{{0, 0}, {1, 1}})));
  EXPECT_FALSE(IsConvex(LShape()));
  Polygon clockwise = ToPolygon(Box{{0, 0}, {1, 1}});
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  EXPECT_FALSE(IsConvex(clockwise));  // the contract is counter-clockwise
  // A pentagram turns left at every vertex but winds twice.
  Polygon pentagram;
  for (int k = 0; k < 5; ++k) {
    const double angle = 2.0 * kPi * (2 * k) / 5;
    pentagram.vertices.push_back({std::cos(angle), std::sin(angle)});
  }
  EXPECT_FALSE(IsConvex(pentagram));
}

TEST(ConvexDecomposition, LShape) {
  ExpectValidDecomposition(LShape());
  EXPECT_EQ(ConvexDecomposition(LShape()).size(), 2u);  // one reflex vertex: two pieces suffice
}

TEST(ConvexDecomposition, UShapeStarCombSpiral) {
  ExpectValidDecomposition(UShape());
  ExpectValidDecomposition(Star(5, 2.0, 0.8));
  ExpectValidDecomposition(Star(12, 3.0, 2.5));
  ExpectValidDecomposition(Comb(6));
  ExpectValidDecomposition(Spiral());
}

TEST(ConvexDecomposition, ClockwiseInputGivesCounterClockwisePieces) {
  Polygon clockwise = UShape();
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  ExpectValidDecomposition(clockwise);
}

TEST(ConvexDecomposition, ConvexInputSplitsOnlyAboveTheVertexLimit) {
  Polygon square = ToPolygon(Box{{0, 0}, {1, 1}});
  EXPECT_EQ(ConvexDecomposition(square).size(), 1u);
  Polygon dodecagon;
  for (int k = 0; k < 12; ++k) {
    dodecagon.vertices.push_back({std::cos(2 * kPi * k / 12), std::sin(2 * kPi * k / 12)});
  }
  ExpectValidDecomposition(dodecagon);
  EXPECT_EQ(ConvexDecomposition(dodecagon).size(), 2u);
}

TEST(ConvexDecomposition, CollinearVerticesAreDropped) {
  // A square with extra points along its edges is one 4-vertex piece.
  const Polygon square{{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}};
  const std::vector<Polygon> pieces = ConvexDecomposition(square);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].vertices.size(), 4u);
  ExpectValidDecomposition(Polygon{{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}});
}

TEST(ConvexDecomposition, TrianglesOnlyWithLimitThree) {
  // A triangulation: n - 2 triangles, fewer when clipping leaves a vertex straight.
  const std::vector<Polygon> pieces = ConvexDecomposition(Comb(3), 3);
  EXPECT_LE(pieces.size(), Comb(3).vertices.size() - 2);
  for (const Polygon& piece : pieces) EXPECT_EQ(piece.vertices.size(), 3u);
  ExpectValidDecomposition(Comb(3), 3);
}

TEST(ConvexDecomposition, RandomSimplePolygons) {
  RandomStream stream = RandomStream::For(2024, 0);
  for (int trial = 0; trial < 40; ++trial) {
    const Polygon polygon = RandomStarShaped(stream, 5 + trial);
    ASSERT_EQ(ValidatePolygon(polygon), std::nullopt);
    ExpectValidDecomposition(polygon);
  }
}

TEST(ConvexDecomposition, RejectsInvalidInput) {
  EXPECT_THROW(ConvexDecomposition(Polygon{{{0, 0}, {3, 0}, {0, 1}, {1, 1}}}),
               std::invalid_argument);
  EXPECT_THROW(ConvexDecomposition(LShape(), 2), std::invalid_argument);
}

TEST(IntersectionArea, ConvexPolygonsByHand) {
  const Polygon triangle{{{0, 0}, {2, 0}, {0, 2}}};
  EXPECT_NEAR(ConvexIntersectionArea(triangle, {{0, 0}, {1, 1}}), 1.0, 1e-12);
  EXPECT_NEAR(ConvexIntersectionArea(triangle, {{1, 0}, {2, 1}}), 0.5, 1e-12);  // int_1^2 (2-x)
  EXPECT_NEAR(ConvexIntersectionArea(triangle, {{-5, -5}, {5, 5}}), 2.0, 1e-12);
  EXPECT_EQ(ConvexIntersectionArea(triangle, {{3, 3}, {4, 4}}), 0.0);
  Polygon clockwise = triangle;
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  EXPECT_NEAR(ConvexIntersectionArea(clockwise, {{1, 0}, {2, 1}}), 0.5, 1e-12);
}

TEST(IntersectionArea, ConcavePolygonsThroughTheirPieces) {
  // The L covers [0.5,1.5] x [0.5,1] and [0.5,1] x [1,1.5].
  EXPECT_NEAR(IntersectionArea(LShape(), {{0.5, 0.5}, {1.5, 1.5}}), 0.75, 1e-12);
  EXPECT_NEAR(IntersectionArea(LShape(), {{1.2, 1.2}, {1.8, 1.8}}), 0.0, 1e-12);
  // The U's notch [1,2] x [1,3] is empty; the rectangle [0,3] x [2,3] meets two arms.
  EXPECT_NEAR(IntersectionArea(UShape(), {{0, 2}, {3, 3}}), 2.0, 1e-12);
  // Unit cells of a grid over the comb add up to its area.
  const std::vector<Polygon> pieces = ConvexDecomposition(Comb(4));
  double total = 0.0;
  for (int x = -1; x < 8; ++x) {
    for (int y = -1; y < 5; ++y)
      total += IntersectionArea(pieces, {{x + 0.3, y + 0.3}, {x + 1.3, y + 1.3}});
  }
  EXPECT_NEAR(total, Area(Comb(4)), 1e-9);
}

TEST(IntersectionArea, Boxes) {
  EXPECT_DOUBLE_EQ(IntersectionArea(Shape{Box{{0, 0}, {2, 2}}}, {{1, 1}, {3, 4}}), 1.0);
  EXPECT_DOUBLE_EQ(IntersectionArea(Shape{Box{{0, 0}, {2, 2}}}, {{2, 0}, {3, 4}}), 0.0);
}

TEST(IntersectionArea, CircleKnownAreas) {
  const Circle circle{{1.0, -2.0}, 1.5};
  const double r = circle.radius, cx = circle.center.x, cy = circle.center.y;
  const double full = kPi * r * r;
  EXPECT_NEAR(IntersectionArea(circle, {{-10, -10}, {10, 10}}), full, 1e-12);
  EXPECT_NEAR(IntersectionArea(circle, {{cx, cy}, {cx + 5, cy + 5}}), full / 4, 1e-12);
  EXPECT_NEAR(IntersectionArea(circle, {{cx - 5, cy}, {cx + 5, cy + 5}}), full / 2, 1e-12);
  const double h = r / std::sqrt(2.0);  // inscribed square
  EXPECT_NEAR(IntersectionArea(circle, {{cx - h, cy - h}, {cx + h, cy + h}}), 2 * r * r, 1e-12);
  EXPECT_NEAR(IntersectionArea(circle, {{cx - 0.1, cy}, {cx + 0.2, cy + 0.5}}), 0.15, 1e-12);
  // Circular segment beyond a chord at distance d: r^2 acos(d/r) - d sqrt(r^2 - d^2).
  const double d = 0.6;
  const double segment = r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
  EXPECT_NEAR(IntersectionArea(circle, {{cx - 5, cy + d}, {cx + 5, cy + 5}}), segment, 1e-12);
  EXPECT_NEAR(IntersectionArea(circle, {{cx + d, cy - 5}, {cx + 5, cy + 5}}), segment, 1e-12);
  EXPECT_EQ(IntersectionArea(circle, {{cx + r, cy}, {cx + 5, cy + 1}}), 0.0);
}

TEST(IntersectionArea, CircleAgreesWithMidpointIntegration) {
  const Circle circle{{0.3, 0.2}, 1.0};
  RandomStream stream = RandomStream::For(5, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const double x0 = -1.5 + 2.5 * stream.Uniform(), y0 = -1.5 + 2.5 * stream.Uniform();
    const Box rect{{x0, y0}, {x0 + 0.2 + stream.Uniform(), y0 + 0.2 + stream.Uniform()}};
    // Midpoint rule on the chord length, 20,000 strips: error well below 1e-6.
    const int strips = 20000;
    double numeric = 0.0;
    const double width = (rect.max.x - rect.min.x) / strips;
    for (int k = 0; k < strips; ++k) {
      const double t = rect.min.x + (k + 0.5) * width - circle.center.x;
      if (std::abs(t) >= circle.radius) continue;
      const double half = std::sqrt(circle.radius * circle.radius - t * t);
      const double lo = std::max(rect.min.y, circle.center.y - half);
      const double hi = std::min(rect.max.y, circle.center.y + half);
      numeric += std::max(0.0, hi - lo) * width;
    }
    EXPECT_NEAR(IntersectionArea(circle, rect), numeric, 1e-5) << "trial " << trial;
  }
}

TEST(IntersectionArea, CircleCellsSumToTheCircle) {
  const Shape circle = Circle{{2.37, 1.61}, 1.3};
  double total = 0.0;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 4; ++y)
      total += IntersectionArea(circle, {{x + 0.0, y + 0.0}, {x + 1.0, y + 1.0}});
  }
  EXPECT_NEAR(total, Area(circle), 1e-12);
}

}  // namespace
}  // namespace hush
