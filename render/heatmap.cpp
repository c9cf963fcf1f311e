#include "render/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/internal/gl_canvas.h"
#include "render/internal/map_layers.h"
#include "render/offscreen_context.h"
#include "render/output_file.h"
#include "render/text.h"

namespace hush {
namespace {

using internal::MapTransform;
using internal::Pixel;
using internal::PixelRect;

constexpr Rgb kPaper{255, 255, 255};
constexpr Rgb kInk{25, 25, 25};
constexpr Rgb kNever{196, 196, 196};  // free cells never visited
constexpr Rgb kHatch{150, 150, 150};

// Where the title, the map and the colour bar go.
struct HeatmapLayout {
  int title_height = 0;
  PixelRect map_area;
  PixelRect bar;  // the colour gradient itself
  int font = 0;

  explicit HeatmapLayout(const HeatmapOptions& options) {
    const double w = options.width, h = options.height;
    font = std::max(10, static_cast<int>(std::lround(h * 0.026)));
    title_height = static_cast<int>(font * 2.6);
    const double margin = std::max(6.0, h * 0.03);
    const double bar_room = std::max(110.0, w * 0.2);
    map_area = {margin, title_height + 0.0, w - bar_room - margin, h - margin};
    const double bar_width = std::max(14.0, w * 0.03);
    // Below the bar: the legend of "never visited" and of blank values, and
    // with a robot's marks, of its start and goal.
    const double legend = options.robot >= 0 ? 6.2 : 3.2;
    bar = {w - bar_room + margin, title_height + h * 0.06, w - bar_room + margin + bar_width,
           h - margin - h * 0.06 - legend * font};
  }
};

void CheckHeatmapInput(const SceneSpec& scene, const std::vector<double>& occupancy,
                       const HeatmapOptions& options) {
  if (!scene.grid) throw std::invalid_argument("heatmap: the scene has no grid");
  CheckCellGrid(*scene.grid);
  if (static_cast<int>(occupancy.size()) != scene.grid->cell_count()) {
    throw std::invalid_argument("heatmap: " + std::to_string(occupancy.size()) +
                                " occupancy values for " +
                                std::to_string(scene.grid->cell_count()) + " cells");
  }
  for (std::size_t c = 0; c < occupancy.size(); ++c) {
    if (!std::isfinite(occupancy[c]) || occupancy[c] < 0.0) {
      throw std::invalid_argument("heatmap: occupancy of cell " + std::to_string(c) + " is " +
                                  std::to_string(occupancy[c]) + ", not a finite value >= 0");
    }
  }
  if (options.width < 160 || options.width > 8192 || options.height < 120 ||
      options.height > 8192) {
    throw std::invalid_argument("heatmap size outside 160..8192 x 120..8192 px");
  }
  if (!std::isfinite(options.max_value) || options.max_value < 0.0) {
    throw std::invalid_argument("heatmap max_value must be finite and >= 0");
  }
  if (options.robot < -1 || options.robot >= static_cast<int>(scene.physics.robots.size())) {
    throw std::invalid_argument("heatmap robot " + std::to_string(options.robot) +
                                " is not a robot of the scene");
  }
  if (!options.terrain_cells.empty() &&
      std::ssize(options.terrain_cells) != scene.grid->cell_count()) {
    throw std::invalid_argument("heatmap: " + std::to_string(options.terrain_cells.size()) +
                                " terrain flags for " + std::to_string(scene.grid->cell_count()) +
                                " cells");
  }
}

bool IsTerrain(const HeatmapOptions& options, int cell) {
  return !options.terrain_cells.empty() && options.terrain_cells[cell];
}

double ScaleTop(const std::vector<double>& occupancy, double max_value) {
  if (max_value > 0.0) return max_value;
  const double largest = *std::max_element(occupancy.begin(), occupancy.end());
  return largest > 0.0 ? largest : 1.0;
}

std::string FormatValue(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// Diagonal lines (x - y constant, `spacing` px apart) across `rect`.
void Hatch(const PixelRect& rect, double spacing, Rgb colour) {
  for (double c = rect.left - rect.bottom; c < rect.right - rect.top; c += spacing) {
    const double low = std::max(rect.top, rect.left - c);
    const double high = std::min(rect.bottom, rect.right - c);
    if (low < high) internal::StrokePath({{low + c, low}, {high + c, high}}, false, 1.2, colour);
  }
}

// The "never visited" look of a free cell.
void DrawNever(const PixelRect& rect, double spacing) {
  internal::FillRect(rect, kNever, 0.92);
  Hatch(rect, spacing, kHatch);
}

PixelRect CellRect(const CellGrid& grid, int cell, const MapTransform& map) {
  const Box box = grid.CellBox(cell);
  const Pixel a = map.ToPixel({box.min.x, box.max.y}), b = map.ToPixel({box.max.x, box.min.y});
  return {a.x, a.y, b.x, b.y};
}

void DrawCells(const CellGrid& grid, const std::vector<double>& occupancy, double top,
               const HeatmapOptions& options, const MapTransform& map, double hatch) {
  for (int cell = 0; cell < grid.cell_count(); ++cell) {
    if (IsTerrain(options, cell)) continue;
    const PixelRect rect = CellRect(grid, cell, map);
    if (occupancy[cell] <= 0.0) {
      DrawNever(rect, hatch);
    } else {
      internal::FillRect(rect, Viridis(occupancy[cell] / top), 0.88);
    }
  }
}

// The swatch of "never visited" under the bar (the text comes later).
PixelRect NeverSwatch(const HeatmapLayout& layout) {
  const PixelRect& bar = layout.bar;
  const double top = bar.bottom + 1.4 * layout.font;
  return {bar.left, top, bar.right, top + layout.font * 1.1};
}

// The start, a solid ring of the robot's size, and the goal, a dashed
// outline of its region, each in the robot's colour on a white underlay.
void DrawStart(Pixel at, double radius, double width, Rgb colour) {
  internal::StrokeCircle(at, radius, width * 2.0, kPaper);
  internal::StrokeCircle(at, radius, width, colour);
}
void DrawGoal(const std::vector<Pixel>& outline, double width, Rgb colour) {
  internal::StrokePath(outline, true, width * 2.0, kPaper);
  internal::StrokePath(outline, true, width, colour, 1.0, internal::Stroke::kDashed);
}

void DrawRobotMarks(const SceneSpec& scene, int robot, const MapTransform& map) {
  if (robot < 0) return;
  const RobotSpec& spec = scene.physics.robots[robot];
  const double width = std::max(2.0, map.scale() * 0.03);
  DrawStart(map.ToPixel(spec.start), spec.radius * map.scale(), width, RobotColour(robot));
  if (robot < static_cast<int>(scene.goals.size())) {
    DrawGoal(internal::ShapeOutline(scene.goals[robot], map), width, RobotColour(robot));
  }
}

// The legend's swatches of the start and the goal, below "blank: below".
PixelRect MarkSwatch(const HeatmapLayout& layout, int row) {
  const PixelRect never = NeverSwatch(layout);
  const double top = never.bottom + (2.2 + 1.5 * row) * layout.font;
  return {never.left, top, never.right, top + layout.font * 1.1};
}
void DrawMarkSwatches(const HeatmapLayout& layout, int robot) {
  if (robot < 0) return;
  const PixelRect start = MarkSwatch(layout, 0), goal = MarkSwatch(layout, 1);
  const double r = 0.45 * start.height();
  DrawStart({0.5 * (start.left + start.right), 0.5 * (start.top + start.bottom)}, r, 1.5,
            RobotColour(robot));
  DrawGoal({{goal.left, goal.top},
            {goal.right, goal.top},
            {goal.right, goal.bottom},
            {goal.left, goal.bottom}},
           1.5, RobotColour(robot));
}

void DrawBar(const PixelRect& bar) {
  constexpr int kSteps = 128;
  for (int k = 0; k < kSteps; ++k) {
    const double y0 = bar.bottom - bar.height() * (k + 1) / kSteps;
    const double y1 = bar.bottom - bar.height() * k / kSteps;
    internal::FillRect({bar.left, y0, bar.right, y1}, Viridis((k + 0.5) / kSteps));
  }
  internal::StrokePath(
      {{bar.left, bar.top}, {bar.right, bar.top}, {bar.right, bar.bottom}, {bar.left, bar.bottom}},
      true, 1.0, kInk);
}

void DrawBarTicks(const PixelRect& bar, double top) {
  for (const double tick : RoundTicks(top)) {
    const double y = bar.bottom - bar.height() * tick / top;
    internal::StrokePath({{bar.right, y}, {bar.right + 6.0, y}}, false, 1.5, kInk);
  }
}

void BarText(cv::Mat& image, const HeatmapLayout& layout, double top, const std::string& label,
             const TextPainter& text) {
  const PixelRect& bar = layout.bar;
  for (const double tick : RoundTicks(top)) {
    const double y = bar.bottom - bar.height() * tick / top;
    text.Draw(image, FormatValue(tick),
              {static_cast<int>(bar.right + 10), static_cast<int>(y + 0.36 * layout.font)},
              layout.font, kInk);
  }
  // The label, rotated to run up beside the bar.
  const int label_font = layout.font;
  int descent = 0;
  const cv::Size size = text.Measure(label, label_font, &descent);
  cv::Mat strip(size.height + descent + 4, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  text.Draw(strip, label, {2, size.height + 1}, label_font, kInk);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x = static_cast<int>(bar.right + 14 + layout.font * 3.2);
  const int y = static_cast<int>(0.5 * (bar.top + bar.bottom) - 0.5 * rotated.rows);
  const cv::Rect where(x, std::max(0, y), rotated.cols, rotated.rows);
  const cv::Rect inside = where & cv::Rect(0, 0, image.cols, image.rows);
  rotated(cv::Rect(0, 0, inside.width, inside.height)).copyTo(image(inside));
}

// "never visited" beside its swatch, what a blank cell means, and with a
// robot's marks "start" and "goal" beside theirs.
void LegendText(cv::Mat& image, const HeatmapLayout& layout, int robot, const TextPainter& text) {
  const PixelRect swatch = NeverSwatch(layout);
  const int font = layout.font * 9 / 10;
  const int x = static_cast<int>(swatch.right + 8);
  text.Draw(image, "never visited", {x, static_cast<int>(swatch.bottom - 0.15 * font)}, font, kInk);
  text.Draw(image, "blank: below " + FormatValue(kBlankBelow),
            {static_cast<int>(swatch.left), static_cast<int>(swatch.bottom + 1.5 * font)}, font,
            kInk);
  if (robot < 0) return;
  for (int row = 0; row < 2; ++row) {
    const PixelRect mark = MarkSwatch(layout, row);
    text.Draw(image, row == 0 ? "start" : "goal", {x, static_cast<int>(mark.bottom - 0.15 * font)},
              font, kInk);
  }
}

void CellText(cv::Mat& image, const CellGrid& grid, const std::vector<double>& occupancy,
              double top, const HeatmapOptions& options, const MapTransform& map,
              const TextPainter& text) {
  const double cell_px = std::min(grid.cell_width(), grid.cell_height()) * map.scale();
  const int font = static_cast<int>(cell_px * 0.2);
  if (font < 10 || grid.cell_count() > 400) return;
  for (int cell = 0; cell < grid.cell_count(); ++cell) {
    if (IsTerrain(options, cell)) continue;
    const std::string value = CellValueText(occupancy[cell]);
    if (value.empty()) continue;
    const Pixel centre = map.ToPixel(grid.Centre(cell));
    const cv::Size size = text.Measure(value, font);
    // Dark text on the bright end of the map, light on the dark end.
    const Rgb colour = occupancy[cell] / top > 0.55 ? kInk : Rgb{245, 245, 245};
    text.Draw(
        image, value,
        {static_cast<int>(centre.x - 0.5 * size.width), static_cast<int>(centre.y + 0.36 * font)},
        font, colour);
  }
}

}  // namespace

std::string CellValueText(double value) {
  if (!(value >= kBlankBelow)) return "";
  char text[32];
  const char* format = value < 10.0 ? "%.2f" : value < 100.0 ? "%.1f" : "%.0f";
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::vector<double> RoundTicks(double top, int count) {
  if (!(top > 0.0) || !std::isfinite(top) || count < 1) return {0.0};
  const double raw = top / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (const double factor : {1.0, 2.0, 2.5, 5.0}) {
    if (factor * power >= raw) {
      step = factor * power;
      break;
    }
  }
  // k * step as a quotient by a power of ten where one divides: 3 * 0.2 is 0.6, not
  // 0.6000000000000001.
  const double divisor = power < 1.0 ? std::round(1.0 / power) : 1.0;
  const double multiple = step * divisor;
  std::vector<double> ticks;
  for (int k = 0; k * step <= top * (1.0 + 1e-9); ++k) ticks.push_back(k * multiple / divisor);
  return ticks;
}

cv::Mat RenderOccupancyHeatmap(const SceneSpec& scene, const std::vector<double>& occupancy,
                               const HeatmapOptions& options) {
  CheckHeatmapInput(scene, occupancy, options);
  const CellGrid& grid = *scene.grid;
  const HeatmapLayout layout(options);
  const MapTransform map(scene.physics.bounds, layout.map_area);
  const double top = ScaleTop(occupancy, options.max_value);
  // The picture: terrain, cells, grid, the robot's start and goal, the bar.
  OffscreenContext context(options.width, options.height, options.samples);
  context.Begin(Sampling::kMultisampled);
  internal::BeginCanvas(options.width, options.height, &kPaper);
  internal::DrawTerrain(scene.physics.bounds, scene.physics.terrain, map);
  const double hatch = std::max(6.0, layout.font * 0.6);
  DrawCells(grid, occupancy, top, options, map, hatch);
  internal::DrawGridLines(grid, map);
  DrawRobotMarks(scene, options.robot, map);
  DrawBar(layout.bar);
  DrawBarTicks(layout.bar, top);
  DrawNever(NeverSwatch(layout), hatch);
  DrawMarkSwatches(layout, options.robot);
  cv::Mat image;
  context.ReadBgr(image);
  // The words: title, bar values and label, cell values.
  const TextPainter regular(FontWeight::kRegular), bold(FontWeight::kBold);
  const int left = static_cast<int>(layout.map_area.left);
  bold.Draw(image, options.title, {left, layout.font * 17 / 10},
            bold.FitHeight(options.title, layout.font * 6 / 5, options.width - 2 * left), kInk);
  BarText(image, layout, top, options.bar_label, regular);
  LegendText(image, layout, options.robot, regular);
  if (options.cell_values) CellText(image, grid, occupancy, top, options, map, regular);
  return image;
}

cv::Point2d HeatmapPixelOf(const SceneSpec& scene, const HeatmapOptions& options, Vec2 point) {
  const Pixel pixel =
      MapTransform(scene.physics.bounds, HeatmapLayout(options).map_area).ToPixel(point);
  return {pixel.x, pixel.y};
}

void WriteOccupancyHeatmap(const std::filesystem::path& path, const SceneSpec& scene,
                           const std::vector<double>& occupancy, const HeatmapOptions& options) {
  WritePng(path, RenderOccupancyHeatmap(scene, occupancy, options));
}

std::vector<double> VisitedOccupancy(const CellGrid& grid, std::span<const EpisodeRecord> records,
                                     int robot) {
  CheckCellGrid(grid);
  if (records.empty()) throw std::invalid_argument("VisitedOccupancy: no records");
  std::vector<double> visits(static_cast<std::size_t>(grid.cell_count()), 0.0);
  for (const EpisodeRecord& record : records) {
    CheckRecord(record, record.robot_count);
    if (robot < 0 || robot >= record.robot_count) {
      throw std::invalid_argument("VisitedOccupancy: robot " + std::to_string(robot) +
                                  " of a record with " + std::to_string(record.robot_count));
    }
    const int n = record.robot_count;
    for (const EpochEntry& entry : record.epochs) {
      visits[grid.CellOf(entry.believed[static_cast<std::size_t>(robot * n + robot)])] += 1.0;
    }
  }
  for (double& value : visits) value /= static_cast<double>(records.size());
  return visits;
}

}  // namespace hush
