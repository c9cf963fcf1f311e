// Drawing primitives of hush_render on the current OpenGL context (legacy
// GL, blending on; lines and disc rims are geometry with a 1 px feathered
// edge, so they look smooth without multisampling), in image pixels: x to the right, y DOWN (row 0
// at the top), so that OffscreenContext::ReadBgr gives the picture upright. And the map transform
// from world metres (y up) into a rectangle of the image.
#pragma once

#include <vector>

#include "render/colour.h"
#include "sim/geometry.h"

namespace hush::internal {

// A point in image pixels (y down).
struct Pixel {
  double x = 0.0;
  double y = 0.0;
};

// A rectangle of the image, [left, right) x [top, bottom) px.
struct PixelRect {
  double left = 0.0;
  double top = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// Maps `world` (m) into `area` as large as fits with the world's aspect
// ratio, centred; y flips (world y up, image y down).
class MapTransform {
 public:
  MapTransform(const Box& world, const PixelRect& area);
  Pixel ToPixel(Vec2 point) const;
  double scale() const { return scale_; }  // px per m
  PixelRect map_rect() const;              // where the world's bounds land

 private:
  Box world_;
  double scale_ = 1.0;
  Pixel origin_;  // pixel of world (min.x, max.y)
};

// Sets up a width x height pixel projection, turns on alpha blending, and
// clears to `background` (when given).
void BeginCanvas(int width, int height, const Rgb* background);

// A convex polygon (pixels in order) filled.
void FillConvex(const std::vector<Pixel>& polygon, Rgb colour, double alpha = 1.0);
void FillRect(const PixelRect& rect, Rgb colour, double alpha = 1.0);
void FillDisc(Pixel centre, double radius, Rgb colour, double alpha = 1.0);

enum class Stroke { kSolid, kDashed };
// A polyline through `points` (closed: back to the first), `width` px.
void StrokePath(const std::vector<Pixel>& points, bool closed, double width, Rgb colour,
                double alpha = 1.0, Stroke stroke = Stroke::kSolid);
void StrokeCircle(Pixel centre, double radius, double width, Rgb colour, double alpha = 1.0,
                  Stroke stroke = Stroke::kSolid);

// The pixels of a circle's outline, enough of them to look round at `radius` px.
std::vector<Pixel> CirclePoints(Pixel centre, double radius);

}  // namespace hush::internal
