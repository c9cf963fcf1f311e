// Plots of hush's figures as PNG through PLplot (its cairo PNG device, no
// display needed): axes with ticks, labels, a legend, series with optional
// shaded bands (e.g. Wilson 95% intervals); and the same data as a .dat
// table that pgfplots reads. Data-driven: a figure is panels of series of
// (x, y, low, high). The figures of `hush run` map onto it as:
//  - success versus q: x = q, one series per policy and world kind (grid,
//    physics), y = success rate, low/high = the 95% interval;
//  - the CCP trace: two panels over the iteration, C-bar and v_full;
//  - the trade-off curve: x = C-bar (or beta), y = v_full or success.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hush {

enum class LineStyle { kSolid, kDashed, kDotted };

struct PlotSeries {
  std::string label{};        // legend entry; names the series' columns in the .dat table
  std::vector<double> x{};    // finite
  std::vector<double> y{};    // finite, one per x
  std::vector<double> low{};  // band under/over y: both empty, or one per x each
  std::vector<double> high{};
  LineStyle style = LineStyle::kSolid;
  int colour = -1;      // palette index 0..9 (blue, orange, green, red, ...); -1: by position
  bool markers = true;  // a dot at every point
};

// Appends the point (x, y) to `series`, and (low, high) to its band.
void AddPoint(PlotSeries& series, double x, double y);
void AddPoint(PlotSeries& series, double x, double y, double low, double high);

// kRight: beside the axes, which then end at 60% of the panel's width.
enum class LegendPlace { kTopRight, kTopLeft, kBottomRight, kBottomLeft, kRight, kNone };

struct PlotPanel {
  std::string title{};
  std::string x_label{};
  std::string y_label{};
  std::vector<PlotSeries> series{};
  std::optional<double> x_min{}, x_max{};  // axis range; unset: the data's, with 4% room
  std::optional<double> y_min{}, y_max{};
  // y is a probability: unset ends are the data's (bands included) kept
  // within [0, 1], at least kMinProbabilitySpan apart, with 4% room, so
  // differences of a few percent show.
  bool probability = false;
  LegendPlace legend = LegendPlace::kTopRight;
  std::string band_label = "shaded: 95% interval";  // legend entry when a series has a band
};

inline constexpr double kMinProbabilitySpan = 0.02;

// Every panel's series are drawn in order, each line narrower than the one
// before, so series that coincide show as stripes of their colours. Axis
// labels print plain decimals (0.960, not 9.60 with x10^-1), titles start
// at the left edge of the axes, and stacked panels keep their x labels
// clear of the titles below.
struct PlotFigure {
  std::vector<PlotPanel> panels{};  // laid out in `columns` columns, row by row
  int columns = 1;
  int width = 1000;  // px, 200..8192
  int height = 640;  // px, 150..8192
};

// The y range `panel` is drawn with (its ends, min then max): given ends,
// else the data's (bands included) with 4% room; for a probability panel
// kept within [0, 1] and at least kMinProbabilitySpan wide, before the room.
std::pair<double, double> PanelYRange(const PlotPanel& panel);

// Throws std::invalid_argument naming the panel and series when the figure
// is malformed: no panels, a panel without series, sizes that differ,
// non-finite values, a band with low > high, an empty axis range, or a size
// out of range.
void CheckPlotFigure(const PlotFigure& figure);

// The figure as a PNG at `path` (temp + rename). Throws what CheckPlotFigure
// throws, std::invalid_argument when `path` does not end in .png, and
// std::runtime_error when PLplot's pngcairo device is missing or the file
// cannot be written.
void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure);

// The data as a pgfplots table: '#' comment lines naming the figure's
// panels, a header row, then one row per distinct x of all series (sorted),
// columns `x` and per series `<label>`, with `<label>_low` and
// `<label>_high` for bands; labels made into column names ([A-Za-z0-9_],
// unique); `nan` where a series has no point at that x (pgfplots:
// `unbounded coords=jump`). Throws what CheckPlotFigure throws.
std::string PlotTable(const PlotFigure& figure);
void WritePlotTable(const std::filesystem::path& path, const PlotFigure& figure);

// Both: the PNG at `png_path` and the table beside it (same stem, .dat).
void WritePlot(const std::filesystem::path& png_path, const PlotFigure& figure);

}  // namespace hush
