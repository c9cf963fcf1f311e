#include "render/internal/gl_canvas.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hush::internal {
namespace {

// Edges fade out over this many pixels: anti-aliasing without multisampling.
constexpr double kFeather = 1.0;

void SetColour(Rgb colour, double alpha) {
  glColor4ub(colour.r, colour.g, colour.b, static_cast<GLubyte>(std::lround(alpha * 255.0)));
}

// A path with a unit offset direction at each point.
struct OffsetPath {
  const std::vector<Pixel>& points;
  const std::vector<Pixel>& normals;
  bool closed = false;
};

// The strip between offsets `from` and `to` (px along the normals), its
// alpha running from `alpha_from` to `alpha_to` across.
void Band(const OffsetPath& path, double from, double to, Rgb colour, double alpha_from,
          double alpha_to) {
  const std::size_t n = path.points.size();
  glBegin(GL_TRIANGLE_STRIP);
  for (std::size_t k = 0; k < n + (path.closed ? 1 : 0); ++k) {
    const Pixel p = path.points[k % n], normal = path.normals[k % n];
    SetColour(colour, alpha_from);
    glVertex2d(p.x + from * normal.x, p.y + from * normal.y);
    SetColour(colour, alpha_to);
    glVertex2d(p.x + to * normal.x, p.y + to * normal.y);
  }
  glEnd();
}

Pixel UnitNormal(Pixel from, Pixel to) {
  const double dx = to.x - from.x, dy = to.y - from.y, length = std::hypot(dx, dy);
  return length > 0.0 ? Pixel{-dy / length, dx / length} : Pixel{0.0, 0.0};
}

// The points less those within a pixel of the last one kept: sub-pixel
// steps (a robot settling at a cell centre) would turn the line's edges
// every which way.
std::vector<Pixel> WithoutJitter(const std::vector<Pixel>& points) {
  std::vector<Pixel> kept;
  kept.reserve(points.size());
  for (const Pixel& p : points) {
    if (kept.empty() || std::hypot(p.x - kept.back().x, p.y - kept.back().y) >= 1.0) {
      kept.push_back(p);
    }
  }
  return kept;
}

// Miter directions at each point of a polyline: the mean of the normals of
// the two segments there, lengthened to keep the width (at most 2 x: a
// sharper turn is cut short rather than spiked).
std::vector<Pixel> MiterNormals(const std::vector<Pixel>& points, bool closed) {
  const std::size_t n = points.size();
  std::vector<Pixel> normals(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool first = k == 0 && !closed, last = k + 1 == n && !closed;
    const Pixel before = first ? Pixel{} : UnitNormal(points[(k + n - 1) % n], points[k]);
    const Pixel after = last ? Pixel{} : UnitNormal(points[k], points[(k + 1) % n]);
    const Pixel sum{before.x + after.x, before.y + after.y};
    const double length = std::hypot(sum.x, sum.y);
    if (length < 1e-9) {
      normals[k] = first ? after : before;
      continue;
    }
    const Pixel mean{sum.x / length, sum.y / length};
    const Pixel side = first ? after : before;
    const double cosine = std::max(mean.x * side.x + mean.y * side.y, 0.5);
    normals[k] = {mean.x / cosine, mean.y / cosine};
  }
  return normals;
}

// A solid line `width` px wide: a core at full alpha and a feathered edge on
// each side. Lines thinner than the feather are fainter instead.
void StrokeSolid(const std::vector<Pixel>& path_points, bool closed, double width, Rgb colour,
                 double alpha) {
  const std::vector<Pixel> points = WithoutJitter(path_points);
  if (points.size() < 2) return;
  const std::vector<Pixel> normals = MiterNormals(points, closed);
  const OffsetPath path{points, normals, closed};
  const double core = std::max(0.5 * (width - kFeather), 0.0);
  const double outer = core + kFeather;
  const double core_alpha = alpha * std::min(1.0, width / kFeather);
  if (core > 0.0) Band(path, -core, core, colour, core_alpha, core_alpha);
  Band(path, core, outer, colour, core_alpha, 0.0);
  Band(path, -core, -outer, colour, core_alpha, 0.0);
}

// The dashes of a path: pieces `dash` px long every `dash + gap` px.
std::vector<std::vector<Pixel>> Dashes(const std::vector<Pixel>& points, bool closed, double dash,
                                       double gap) {
  std::vector<std::vector<Pixel>> pieces(1);
  bool drawing = true;
  double left = dash;  // px until the current dash or gap ends
  pieces.back().push_back(points.front());
  const std::size_t segments = points.size() - (closed ? 0 : 1);
  for (std::size_t k = 0; k < segments; ++k) {
    Pixel from = points[k];
    const Pixel to = points[(k + 1) % points.size()];
    double length = std::hypot(to.x - from.x, to.y - from.y);
    while (length > left) {
      const double t = left / length;
      from = {from.x + t * (to.x - from.x), from.y + t * (to.y - from.y)};
      length -= left;
      if (drawing) pieces.back().push_back(from);
      if (!drawing) pieces.push_back({from});
      drawing = !drawing;
      left = drawing ? dash : gap;
    }
    left -= length;
    if (drawing) pieces.back().push_back(to);
  }
  if (pieces.back().size() < 2) pieces.pop_back();
  return pieces;
}

}  // namespace

MapTransform::MapTransform(const Box& world, const PixelRect& area) : world_(world) {
  const double world_width = world.max.x - world.min.x;
  const double world_height = world.max.y - world.min.y;
  scale_ = std::min(area.width() / world_width, area.height() / world_height);
  origin_ = {area.left + 0.5 * (area.width() - scale_ * world_width),
             area.top + 0.5 * (area.height() - scale_ * world_height)};
}

Pixel MapTransform::ToPixel(Vec2 point) const {
  return {origin_.x + scale_ * (point.x - world_.min.x),
          origin_.y + scale_ * (world_.max.y - point.y)};
}

PixelRect MapTransform::map_rect() const {
  const Pixel top_left = ToPixel({world_.min.x, world_.max.y});
  const Pixel bottom_right = ToPixel({world_.max.x, world_.min.y});
  return {top_left.x, top_left.y, bottom_right.x, bottom_right.y};
}

void BeginCanvas(int width, int height, const Rgb* background) {
  glViewport(0, 0, width, height);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // Image row y at window y: OSMesa's buffer row 0 is window y 0.
  glOrtho(0.0, width, 0.0, height, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (background == nullptr) return;
  glClearColor(background->r / 255.0f, background->g / 255.0f, background->b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void FillConvex(const std::vector<Pixel>& polygon, Rgb colour, double alpha) {
  SetColour(colour, alpha);
  glBegin(GL_TRIANGLE_FAN);
  for (const Pixel& p : polygon) glVertex2d(p.x, p.y);
  glEnd();
}

void FillRect(const PixelRect& rect, Rgb colour, double alpha) {
  FillConvex({{rect.left, rect.top},
              {rect.right, rect.top},
              {rect.right, rect.bottom},
              {rect.left, rect.bottom}},
             colour, alpha);
}

std::vector<Pixel> CirclePoints(Pixel centre, double radius) {
  const int segments = std::clamp(static_cast<int>(radius * 1.5), 24, 160);
  std::vector<Pixel> points(segments);
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / segments;
    points[k] = {centre.x + radius * std::cos(angle), centre.y + radius * std::sin(angle)};
  }
  return points;
}

void FillDisc(Pixel centre, double radius, Rgb colour, double alpha) {
  // The disc less half the feather, then its rim fading out over the feather.
  FillConvex(CirclePoints(centre, std::max(radius - 0.5 * kFeather, 0.0)), colour, alpha);
  const std::vector<Pixel> rim = CirclePoints(centre, radius);
  std::vector<Pixel> outward(rim.size());
  for (std::size_t k = 0; k < rim.size(); ++k) {
    outward[k] = {(rim[k].x - centre.x) / radius, (rim[k].y - centre.y) / radius};
  }
  Band({rim, outward, true}, -0.5 * kFeather, 0.5 * kFeather, colour, alpha, 0.0);
}

void StrokePath(const std::vector<Pixel>& points, bool closed, double width, Rgb colour,
                double alpha, Stroke stroke) {
  if (points.size() < 2) return;
  if (stroke == Stroke::kSolid) {
    StrokeSolid(points, closed, width, colour, alpha);
    return;
  }
  // Dashes of three widths and gaps of two, along the whole path.
  const double dash = std::max(4.0, 3.0 * width), gap = std::max(3.0, 2.0 * width);
  for (const std::vector<Pixel>& piece : Dashes(points, closed, dash, gap)) {
    StrokeSolid(piece, false, width, colour, alpha);
  }
}

void StrokeCircle(Pixel centre, double radius, double width, Rgb colour, double alpha,
                  Stroke stroke) {
  StrokePath(CirclePoints(centre, radius), true, width, colour, alpha, stroke);
}

}  // namespace hush::internal
