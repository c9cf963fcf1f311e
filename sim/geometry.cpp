#include "sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace hush {
namespace {

// Relative sine below which a turn counts as straight in the decomposition.
constexpr double kStraightTolerance = 1e-12;

int Sign(double value) { return (value > 0.0) - (value < 0.0); }

// Sign of the turn a -> b -> c: +1 left, -1 right, 0 collinear.
int Orientation(Vec2 a, Vec2 b, Vec2 c) { return Sign(Cross(b - a, c - a)); }

// Whether p, known to be collinear with segment ab, lies on it.
bool OnSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Whether the closed segments pq and rs share a point.
bool SegmentsIntersect(Vec2 p, Vec2 q, Vec2 r, Vec2 s) {
  const int o1 = Orientation(p, q, r), o2 = Orientation(p, q, s);
  const int o3 = Orientation(r, s, p), o4 = Orientation(r, s, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && OnSegment(p, q, r)) || (o2 == 0 && OnSegment(p, q, s)) ||
         (o3 == 0 && OnSegment(r, s, p)) || (o4 == 0 && OnSegment(r, s, q));
}

bool Finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string EdgeName(int i, int n) { return std::to_string(i) + "-" + std::to_string((i + 1) % n); }

// The first pair of edges that cross, touch or fold back onto each other.
std::optional<std::string> FindSelfIntersection(const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vec2 p = v[i], q = v[(i + 1) % n], r = v[j], s = v[(j + 1) % n];
      const bool next = j == i + 1, wrap = i == 0 && j == n - 1;
      bool bad = false;
      if (next || wrap) {
        // Adjacent edges share one vertex; they only fail by folding back.
        const Vec2 shared = next ? q : p;
        const Vec2 a = next ? p : q, b = next ? s : r;
        bad = Orientation(shared, a, b) == 0 && Dot(a - shared, b - shared) > 0.0;
      } else {
        bad = SegmentsIntersect(p, q, r, s);
      }
      if (bad) {
        return "self-intersecting: edges " + EdgeName(i, n) + " and " + EdgeName(j, n) +
               (next || wrap ? " fold back onto each other" : " cross or touch");
      }
    }
  }
  return std::nullopt;
}

double TurnSine(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 e1 = b - a, e2 = c - b;
  return Cross(e1, e2) / (Length(e1) * Length(e2));
}

}  // namespace

std::optional<std::string> ValidatePolygon(const Polygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices;
  const int n = static_cast<int>(v.size());
  if (n < 3) return "a polygon needs at least 3 vertices, got " + std::to_string(n);
  for (int i = 0; i < n; ++i) {
    if (!Finite(v[i])) return "vertex " + std::to_string(i) + " has a non-finite coordinate";
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (v[i] == v[j]) {
        return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " coincide";
      }
    }
  }
  // Zero area relative to the polygon's extent (all vertices nearly collinear).
  double extent = 0.0;
  for (const Vec2& p : v) extent = std::max(extent, Distance(p, v[0]));
  if (std::abs(SignedArea(polygon)) <= 1e-12 * extent * extent) {
    // A symmetric bow-tie has zero area too, but its vertices are not on one
    // line: what is wrong with it is that its edges cross.
    bool collinear = true;
    for (const Vec2& p : v) {
      collinear = collinear && std::abs(Cross(v[1] - v[0], p - v[0])) <= 1e-12 * extent * extent;
    }
    if (!collinear) {
      if (auto crossing = FindSelfIntersection(v)) return crossing;
    }
    return "zero area";
  }
  return FindSelfIntersection(v);
}

std::optional<std::string> ValidateBox(const Box& box) {
  if (!Finite(box.min) || !Finite(box.max)) return "box has a non-finite coordinate";
  if (!(box.min.x < box.max.x) || !(box.min.y < box.max.y)) {
    return "box needs min < max on both axes (zero or negative area)";
  }
  return std::nullopt;
}

std::optional<std::string> ValidateCircle(const Circle& circle) {
  if (!Finite(circle.center) || !std::isfinite(circle.radius)) {
    return "circle has a non-finite centre or radius";
  }
  if (!(circle.radius > 0.0)) return "circle radius must be > 0";
  return std::nullopt;
}

std::optional<std::string> ValidateShape(const Shape& shape) {
  return std::visit(
      [](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Polygon>) return ValidatePolygon(s);
        if constexpr (std::is_same_v<T, Box>) return ValidateBox(s);
        if constexpr (std::is_same_v<T, Circle>) return ValidateCircle(s);
      },
      shape);
}

double SignedArea(const Polygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices;
  if (v.size() < 3) return 0.0;
  // Relative to the first vertex, to limit cancellation far from the origin.
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) twice += Cross(v[i] - v[0], v[i + 1] - v[0]);
  return 0.5 * twice;
}

double Area(const Polygon& polygon) { return std::abs(SignedArea(polygon)); }
double Area(const Box& box) { return (box.max.x - box.min.x) * (box.max.y - box.min.y); }
double Area(const Circle& circle) { return std::numbers::pi * circle.radius * circle.radius; }
double Area(const Shape& shape) {
  return std::visit([](const auto& s) { return Area(s); }, shape);
}

Polygon CounterClockwise(Polygon polygon) {
  if (SignedArea(polygon) < 0.0) std::reverse(polygon.vertices.begin(), polygon.vertices.end());
  return polygon;
}

bool IsConvex(const Polygon& polygon, double tolerance) {
  const std::vector<Vec2>& v = polygon.vertices;
  const std::size_t n = v.size();
  if (n < 3 || SignedArea(polygon) <= 0.0) return false;
  // Left turns only, and turning once around (a pentagram turns left twice around).
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
    if (TurnSine(a, b, c) < -tolerance) return false;
    turning += std::atan2(Cross(b - a, c - b), Dot(b - a, c - b));
  }
  return std::abs(turning - 2.0 * std::numbers::pi) < 1e-6;
}

bool Contains(const Polygon& polygon, Vec2 point) {
  const std::vector<Vec2>& v = polygon.vertices;
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    // Edge j -> i crosses the horizontal ray to the right of the point.
    if ((v[i].y > point.y) != (v[j].y > point.y) &&
        point.x < v[j].x + (point.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y)) {
      inside = !inside;
    }
  }
  return inside;
}

bool Contains(const Box& box, Vec2 point) {
  return box.min.x < point.x && point.x < box.max.x && box.min.y < point.y && point.y < box.max.y;
}

bool Contains(const Circle& circle, Vec2 point) {
  const Vec2 d = point - circle.center;
  return Dot(d, d) < circle.radius * circle.radius;
}

bool Contains(const Shape& shape, Vec2 point) {
  return std::visit([point](const auto& s) { return Contains(s, point); }, shape);
}

double BoundaryDistance(const Polygon& polygon, Vec2 point) {
  const std::vector<Vec2>& v = polygon.vertices;
  double best = INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % v.size()];
    const Vec2 ab = b - a;
    const double t = std::clamp(Dot(point - a, ab) / Dot(ab, ab), 0.0, 1.0);
    best = std::min(best, Distance(point, a + t * ab));
  }
  return best;
}

double BoundaryDistance(const Box& box, Vec2 point) {
  return BoundaryDistance(ToPolygon(box), point);
}

double BoundaryDistance(const Circle& circle, Vec2 point) {
  return std::abs(Distance(point, circle.center) - circle.radius);
}

double BoundaryDistance(const Shape& shape, Vec2 point) {
  return std::visit([point](const auto& s) { return BoundaryDistance(s, point); }, shape);
}

Polygon ToPolygon(const Box& box) {
  return {{box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}}};
}

// ---------------------------------------------------------------------------
// Convex decomposition
// ---------------------------------------------------------------------------
namespace {

using IndexRing = std::vector<int>;  // indices into the polygon's vertices, cyclic

// Whether the turn at ring[k] is straight (collinear, going on).
bool StraightAt(const std::vector<Vec2>& v, const IndexRing& ring, std::size_t k) {
  const std::size_t n = ring.size();
  const Vec2 a = v[ring[(k + n - 1) % n]], b = v[ring[k]], c = v[ring[(k + 1) % n]];
  return std::abs(TurnSine(a, b, c)) <= kStraightTolerance && Dot(b - a, c - b) > 0.0;
}

// Drops straight vertices from a ring (they change neither shape nor area).
void DropStraight(const std::vector<Vec2>& v, IndexRing& ring) {
  for (bool dropped = true; dropped && ring.size() > 3;) {
    dropped = false;
    for (std::size_t k = 0; k < ring.size() && !dropped; ++k) {
      if (StraightAt(v, ring, k)) {
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
        dropped = true;
      }
    }
  }
}

// Whether p lies in the closed counter-clockwise triangle abc.
bool InClosedTriangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  return Cross(b - a, p - a) >= 0.0 && Cross(c - b, p - b) >= 0.0 && Cross(a - c, p - c) >= 0.0;
}

// Smallest angle of triangle abc (rad): the ear-quality measure.
double MinAngle(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 at, Vec2 p, Vec2 q) {
    return std::atan2(std::abs(Cross(p - at, q - at)), Dot(p - at, q - at));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Ear clipping of a counter-clockwise ring without straight vertices; picks
// the fattest ear each time to avoid slivers.
std::vector<IndexRing> Triangulate(const std::vector<Vec2>& v, IndexRing ring) {
  std::vector<IndexRing> triangles;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t best = n;
    double best_quality = -1.0;
    for (std::size_t k = 0; k < n; ++k) {
      const int ia = ring[(k + n - 1) % n], ib = ring[k], ic = ring[(k + 1) % n];
      const Vec2 a = v[ia], b = v[ib], c = v[ic];
      if (TurnSine(a, b, c) <= kStraightTolerance) continue;  // reflex or straight
      bool empty = true;
      for (int other : ring) {
        if (other != ia && other != ib && other != ic && InClosedTriangle(a, b, c, v[other])) {
          empty = false;
          break;
        }
      }
      const double quality = empty ? MinAngle(a, b, c) : -1.0;
      if (quality > best_quality) best_quality = quality, best = k;
    }
    if (best == n) {
      throw std::invalid_argument("ConvexDecomposition: no ear found (polygon nearly degenerate)");
    }
    triangles.push_back({ring[(best + n - 1) % n], ring[best], ring[(best + 1) % n]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(best));
    DropStraight(v, ring);
  }
  triangles.push_back(ring);
  return triangles;
}

// Corners of a ring that are not straight; -1 when some corner turns right.
int ConvexCornerCount(const std::vector<Vec2>& v, const IndexRing& ring) {
  const std::size_t n = ring.size();
  int corners = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double sine = TurnSine(v[ring[(k + n - 1) % n]], v[ring[k]], v[ring[(k + 1) % n]]);
    if (sine < -kStraightTolerance) return -1;
    if (sine > kStraightTolerance) ++corners;
  }
  return corners;
}

// The union of two pieces across their shared edge, or empty when they share none.
IndexRing MergeAcrossSharedEdge(const IndexRing& a, const IndexRing& b) {
  const std::size_t na = a.size(), nb = b.size();
  for (std::size_t i = 0; i < na; ++i) {
    const int u = a[i], w = a[(i + 1) % na];
    for (std::size_t j = 0; j < nb; ++j) {
      if (b[j] != w || b[(j + 1) % nb] != u) continue;
      // a walked from w around to u, then b's vertices strictly between u and w.
      IndexRing merged;
      for (std::size_t k = 1; k <= na; ++k) merged.push_back(a[(i + k) % na]);
      for (std::size_t k = 2; k < nb; ++k) merged.push_back(b[(j + k) % nb]);
      return merged;
    }
  }
  return {};
}

// Hertel-Mehlhorn: merge adjacent pieces while the union is convex and small.
void MergePieces(const std::vector<Vec2>& v, std::vector<IndexRing>& pieces, int max_vertices) {
  for (bool merged_any = true; merged_any;) {
    merged_any = false;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      for (std::size_t q = p + 1; q < pieces.size(); ++q) {
        IndexRing merged = MergeAcrossSharedEdge(pieces[p], pieces[q]);
        if (merged.empty()) continue;
        const int corners = ConvexCornerCount(v, merged);
        if (corners < 3 || corners > max_vertices) continue;
        pieces[p] = std::move(merged);
        pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(q));
        merged_any = true;
        q = p;  // piece p changed: look at every other piece again
      }
    }
  }
}

}  // namespace

std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices) {
  if (max_vertices < 3) throw std::invalid_argument("ConvexDecomposition: max_vertices < 3");
  if (auto problem = ValidatePolygon(polygon)) {
    throw std::invalid_argument("ConvexDecomposition: invalid polygon: " + *problem);
  }
  const std::vector<Vec2> v = CounterClockwise(polygon).vertices;
  IndexRing ring(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) ring[i] = static_cast<int>(i);
  DropStraight(v, ring);

  std::vector<IndexRing> pieces = Triangulate(v, std::move(ring));
  MergePieces(v, pieces, max_vertices);

  // Straight vertices were kept for matching shared edges; drop them now.
  std::vector<Polygon> result;
  for (IndexRing& piece : pieces) {
    DropStraight(v, piece);
    Polygon out;
    for (int index : piece) out.vertices.push_back(v[index]);
    result.push_back(std::move(out));
  }
  return result;
}

// ---------------------------------------------------------------------------
// Area inside an axis-aligned rectangle
// ---------------------------------------------------------------------------
namespace {

// One Sutherland-Hodgman pass: keeps the part with sign * (p[axis] - bound) >= 0.
std::vector<Vec2> ClipAxis(const std::vector<Vec2>& in, int axis, double bound, double sign) {
  auto coordinate = [axis](Vec2 p) { return axis == 0 ? p.x : p.y; };
  auto inside = [&](Vec2 p) { return sign * (coordinate(p) - bound) >= 0.0; };
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec2 a = in[i], b = in[(i + 1) % in.size()];
    if (inside(a)) out.push_back(a);
    if (inside(a) != inside(b)) {
      const double t = (bound - coordinate(a)) / (coordinate(b) - coordinate(a));
      Vec2 crossing = a + t * (b - a);
      (axis == 0 ? crossing.x : crossing.y) = bound;  // exactly on the line
      out.push_back(crossing);
    }
  }
  return out;
}

// Antiderivative of sqrt(r^2 - t^2) on [-r, r].
double HalfChordIntegral(double t, double r) {
  const double s = std::clamp(t / r, -1.0, 1.0);
  return 0.5 * (t * std::sqrt(std::max(0.0, r * r - t * t)) + r * r * std::asin(s));
}

}  // namespace

double ConvexIntersectionArea(const Polygon& convex, const Box& rectangle) {
  std::vector<Vec2> clipped = convex.vertices;
  clipped = ClipAxis(clipped, 0, rectangle.min.x, +1.0);
  clipped = ClipAxis(clipped, 0, rectangle.max.x, -1.0);
  clipped = ClipAxis(clipped, 1, rectangle.min.y, +1.0);
  clipped = ClipAxis(clipped, 1, rectangle.max.y, -1.0);
  return Area(Polygon{std::move(clipped)});
}

double IntersectionArea(const std::vector<Polygon>& convex_pieces, const Box& rectangle) {
  double area = 0.0;
  for (const Polygon& piece : convex_pieces) area += ConvexIntersectionArea(piece, rectangle);
  return area;
}

double IntersectionArea(const Polygon& polygon, const Box& rectangle) {
  return IntersectionArea(ConvexDecomposition(polygon), rectangle);
}

double IntersectionArea(const Box& box, const Box& rectangle) {
  const double w = std::min(box.max.x, rectangle.max.x) - std::max(box.min.x, rectangle.min.x);
  const double h = std::min(box.max.y, rectangle.max.y) - std::max(box.min.y, rectangle.min.y);
  return w > 0.0 && h > 0.0 ? w * h : 0.0;
}

double IntersectionArea(const Circle& circle, const Box& rectangle) {
  // Centre the circle at the origin; integrate over t = x the length of
  // [y0, y1] intersected with the chord [-h(t), h(t)], h(t) = sqrt(r^2 - t^2).
  const double r = circle.radius;
  const double x0 = std::max(rectangle.min.x - circle.center.x, -r);
  const double x1 = std::min(rectangle.max.x - circle.center.x, r);
  const double y0 = rectangle.min.y - circle.center.y, y1 = rectangle.max.y - circle.center.y;
  if (x0 >= x1 || y0 >= y1) return 0.0;

  // The integrand's form changes where h(t) = |y0| or |y1|.
  std::vector<double> knots = {x0, x1};
  for (double y : {y0, y1}) {
    if (std::abs(y) >= r) continue;
    const double s = std::sqrt(r * r - y * y);
    for (double t : {-s, s}) {
      if (x0 < t && t < x1) knots.push_back(t);
    }
  }
  std::sort(knots.begin(), knots.end());

  double area = 0.0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double a = knots[k], b = knots[k + 1];
    if (b <= a) continue;
    const double mid = 0.5 * (a + b);
    const double h = std::sqrt(std::max(0.0, r * r - mid * mid));
    const bool upper_is_chord = h<y1, lower_is_chord = -h> y0;
    if (std::min(h, y1) <= std::max(-h, y0)) continue;  // no overlap on this strip
    const double chord = HalfChordIntegral(b, r) - HalfChordIntegral(a, r);
    const double upper = upper_is_chord ? chord : y1 * (b - a);
    const double lower = lower_is_chord ? -chord : y0 * (b - a);
    area += upper - lower;
  }
  return area;
}

double IntersectionArea(const Shape& shape, const Box& rectangle) {
  return std::visit([&rectangle](const auto& s) { return IntersectionArea(s, rectangle); }, shape);
}

}  // namespace hush
