#include "render/internal/gl_canvas.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hush::internal {
namespace {

void SetColour(Rgb colour, double alpha) {
  glColor4ub(colour.r, colour.g, colour.b, static_cast<GLubyte>(std::lround(alpha * 255.0)));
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
  glEnable(GL_LINE_SMOOTH);
  glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
  if (background == nullptr) return;
  glClearColor(background->r / 255.0f, background->g / 255.0f, background->b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void FillTriangles(const std::vector<Pixel>& corners, Rgb colour, double alpha) {
  SetColour(colour, alpha);
  glBegin(GL_TRIANGLES);
  for (const Pixel& p : corners) glVertex2d(p.x, p.y);
  glEnd();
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
  FillConvex(CirclePoints(centre, radius), colour, alpha);
}

void StrokePath(const std::vector<Pixel>& points, bool closed, double width, Rgb colour,
                double alpha, Stroke stroke) {
  if (points.size() < 2) return;
  SetColour(colour, alpha);
  glLineWidth(static_cast<GLfloat>(width));
  if (stroke == Stroke::kDashed) {
    // Dashes and gaps of about three line widths.
    glLineStipple(std::max(1, static_cast<int>(std::lround(width))), 0x0F0F);
    glEnable(GL_LINE_STIPPLE);
  }
  glBegin(closed ? GL_LINE_LOOP : GL_LINE_STRIP);
  for (const Pixel& p : points) glVertex2d(p.x, p.y);
  glEnd();
  glDisable(GL_LINE_STIPPLE);
}

void StrokeCircle(Pixel centre, double radius, double width, Rgb colour, double alpha,
                  Stroke stroke) {
  StrokePath(CirclePoints(centre, radius), true, width, colour, alpha, stroke);
}

}  // namespace hush::internal
