#include "render/plot.h"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include "render/colour.h"
#include "render/output_file.h"

namespace hush {
namespace {

// Tableau's ten: blue, orange, green, red, purple, brown, pink, grey, olive, cyan.
constexpr std::array<Rgb, 10> kPalette{{{31, 119, 180},
                                        {255, 127, 14},
                                        {44, 160, 44},
                                        {214, 39, 40},
                                        {148, 103, 189},
                                        {140, 86, 75},
                                        {227, 119, 194},
                                        {127, 127, 127},
                                        {188, 189, 34},
                                        {23, 190, 207}}};
// PLplot colour map 0: 0 background, 1 ink, 2 grid, 3.. series, 13.. bands.
constexpr const char* kMarker = "•";  // a dot at each point, in the current font
constexpr int kInk = 1, kGridColour = 2, kSeriesColour = 3, kBandColour = 13, kLegendBand = 23;

std::string Where(std::size_t panel, const PlotSeries* series) {
  std::string text = "plot panel " + std::to_string(panel + 1);
  if (series != nullptr) text += ", series \"" + series->label + "\"";
  return text;
}

void CheckValues(const std::vector<double>& values, const std::string& where, const char* name) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      throw std::invalid_argument(where + ": " + name + "[" + std::to_string(k) +
                                  "] is not finite");
    }
  }
}

void CheckSeries(const PlotSeries& series, const std::string& where) {
  const std::size_t n = series.x.size();
  if (n == 0 || series.y.size() != n) {
    throw std::invalid_argument(where + ": " + std::to_string(n) + " x and " +
                                std::to_string(series.y.size()) + " y values");
  }
  const bool band = !series.low.empty() || !series.high.empty();
  if (band && (series.low.size() != n || series.high.size() != n)) {
    throw std::invalid_argument(where + ": a band needs one low and one high per x");
  }
  if (series.colour < -1 || series.colour >= static_cast<int>(kPalette.size())) {
    throw std::invalid_argument(where + ": colour outside -1..9");
  }
  CheckValues(series.x, where, "x");
  CheckValues(series.y, where, "y");
  CheckValues(series.low, where, "low");
  CheckValues(series.high, where, "high");
  for (std::size_t k = 0; band && k < n; ++k) {
    if (series.low[k] > series.high[k]) {
      throw std::invalid_argument(where + ": low[" + std::to_string(k) + "] > high");
    }
  }
}

struct Range {
  double min = 0.0;
  double max = 0.0;
};

// The axis range of a panel: given ends, or the data's with 4% room.
Range AxisRange(const std::vector<PlotSeries>& all, bool x_axis, std::optional<double> given_min,
                std::optional<double> given_max) {
  double low = INFINITY, high = -INFINITY;
  for (const PlotSeries& series : all) {
    for (const auto* values :
         x_axis ? std::vector{&series.x} : std::vector{&series.y, &series.low, &series.high}) {
      for (const double v : *values) {
        low = std::min(low, v);
        high = std::max(high, v);
      }
    }
  }
  if (high - low < 1e-12) {
    low -= 0.5;
    high += 0.5;
  }
  const double room = 0.04 * (high - low);
  return {given_min.value_or(low - room), given_max.value_or(high + room)};
}

// A probability axis: the data's range within [0, 1], at least
// kMinProbabilitySpan wide, with 4% room; given ends as given.
Range ProbabilityRange(const std::vector<PlotSeries>& all, std::optional<double> given_min,
                       std::optional<double> given_max) {
  double low = INFINITY, high = -INFINITY;
  for (const PlotSeries& series : all) {
    for (const auto* values : {&series.y, &series.low, &series.high}) {
      for (const double v : *values) {
        low = std::min(low, v);
        high = std::max(high, v);
      }
    }
  }
  low = std::clamp(low, 0.0, 1.0);
  high = std::clamp(high, 0.0, 1.0);
  if (high - low < kMinProbabilitySpan) {
    const double centre =
        std::clamp(0.5 * (low + high), 0.5 * kMinProbabilitySpan, 1.0 - 0.5 * kMinProbabilitySpan);
    low = centre - 0.5 * kMinProbabilitySpan;
    high = centre + 0.5 * kMinProbabilitySpan;
  }
  const double room = 0.04 * (high - low);
  return {given_min.value_or(low - room), given_max.value_or(high + room)};
}

int SeriesColour(const PlotSeries& series, std::size_t position) {
  return series.colour >= 0 ? series.colour : static_cast<int>(position % kPalette.size());
}

bool HasBand(const PlotSeries& series) { return !series.low.empty(); }

void SetUpColours() {
  plscmap0n(32);
  plscol0a(0, 255, 255, 255, 1.0);
  plscol0a(kInk, 30, 30, 30, 1.0);
  plscol0a(kGridColour, 215, 215, 215, 1.0);
  for (std::size_t k = 0; k < kPalette.size(); ++k) {
    const Rgb c = kPalette[k];
    plscol0a(kSeriesColour + static_cast<int>(k), c.r, c.g, c.b, 1.0);
    plscol0a(kBandColour + static_cast<int>(k), c.r, c.g, c.b, 0.18);
  }
  plscol0a(kLegendBand, 150, 150, 150, 0.35);
}

PLINT LineStyleCode(LineStyle style) {
  switch (style) {
    case LineStyle::kDashed:
      return 3;
    case LineStyle::kDotted:
      return 2;
    case LineStyle::kSolid:
      break;
  }
  return 1;
}

void DrawBand(const PlotSeries& series, int colour) {
  if (series.x.size() < 2) {  // a band of one point: its interval as a bar
    plcol0(kBandColour + colour);
    plwidth(6.0);
    PLFLT xs[2] = {series.x[0], series.x[0]}, ys[2] = {series.low[0], series.high[0]};
    plline(2, xs, ys);
    plwidth(1.0);
    return;
  }
  // x forward along high, back along low.
  std::vector<PLFLT> xs(series.x.begin(), series.x.end()),
      ys(series.high.begin(), series.high.end());
  xs.insert(xs.end(), series.x.rbegin(), series.x.rend());
  ys.insert(ys.end(), series.low.rbegin(), series.low.rend());
  plcol0(kBandColour + colour);
  plfill(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
}

// Line `position` of `count`: the first widest, the last 2 px.
double LineWidth(std::size_t position, std::size_t count) {
  return count < 2 ? 2.4 : 2.0 + 3.0 * static_cast<double>(count - 1 - position) / (count - 1);
}

void DrawSeries(const PlotSeries& series, int colour, double width) {
  plcol0(kSeriesColour + colour);
  pllsty(LineStyleCode(series.style));
  plwidth(width);
  plline(static_cast<PLINT>(series.x.size()), series.x.data(), series.y.data());
  pllsty(1);
  if (series.markers) {
    plstring(static_cast<PLINT>(series.x.size()), series.x.data(), series.y.data(), kMarker);
  }
}

PLINT LegendPosition(LegendPlace place) {
  const PLINT inside = PL_POSITION_VIEWPORT | PL_POSITION_INSIDE;
  switch (place) {
    case LegendPlace::kTopLeft:
      return inside | PL_POSITION_TOP | PL_POSITION_LEFT;
    case LegendPlace::kBottomRight:
      return inside | PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
    case LegendPlace::kBottomLeft:
      return inside | PL_POSITION_BOTTOM | PL_POSITION_LEFT;
    case LegendPlace::kRight:
      return PL_POSITION_VIEWPORT | PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
    default:
      break;
  }
  return inside | PL_POSITION_TOP | PL_POSITION_RIGHT;
}

void DrawLegend(const PlotPanel& panel) {
  if (panel.legend == LegendPlace::kNone) return;
  std::vector<PLINT> options, text_colours, box_colours, box_patterns, line_colours, line_styles,
      symbol_colours, symbol_numbers;
  std::vector<PLFLT> box_scales, box_widths, line_widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  bool band = false;
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const PlotSeries& series = panel.series[k];
    const int colour = kSeriesColour + SeriesColour(series, k);
    options.push_back(PL_LEGEND_LINE | (series.markers ? PL_LEGEND_SYMBOL : 0));
    texts.push_back(series.label.c_str());
    line_colours.push_back(colour);
    line_styles.push_back(LineStyleCode(series.style));
    symbol_colours.push_back(colour);
    band = band || HasBand(series);
  }
  if (band) {
    options.push_back(PL_LEGEND_COLOR_BOX);
    texts.push_back(panel.band_label.c_str());
    line_colours.push_back(kInk);
    line_styles.push_back(1);
    symbol_colours.push_back(kInk);
  }
  const std::size_t n = options.size();
  text_colours.assign(n, kInk);
  box_colours.assign(n, kLegendBand);
  box_patterns.assign(n, 0);
  box_scales.assign(n, 0.8);
  box_widths.assign(n, 1.0);
  line_widths.assign(n, 2.4);
  symbol_scales.assign(n, 1.0);
  symbol_numbers.assign(n, 1);
  symbols.assign(n, kMarker);
  PLFLT width = 0, height = 0;
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           LegendPosition(panel.legend), 0.02, 0.03, 0.08, 0, kInk, 1, 0, 0, static_cast<PLINT>(n),
           options.data(), 0.7, 0.9, 2.0, 0.0, text_colours.data(), texts.data(),
           box_colours.data(), box_patterns.data(), box_scales.data(), box_widths.data(),
           line_colours.data(), line_styles.data(), line_widths.data(), symbol_colours.data(),
           symbol_scales.data(), symbol_numbers.data(), symbols.data());
}

// `rows` of panels stacked: room below each for its x label clear of the
// next panel's title.
void DrawPanel(const PlotPanel& panel, int rows) {
  const Range x = AxisRange(panel.series, true, panel.x_min, panel.x_max);
  const auto [y_min, y_max] = PanelYRange(panel);
  pladv(0);
  plvpor(0.1, panel.legend == LegendPlace::kRight ? 0.6 : 0.96, rows > 1 ? 0.2 : 0.15,
         rows > 1 ? 0.85 : 0.89);
  plwind(x.min, x.max, y_min, y_max);
  // Grid first, so the data lies over it; then bands, lines, frame, labels.
  plcol0(kGridColour);
  plwidth(1.0);
  plbox("g", 0.0, 0, "g", 0.0, 0);
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    if (HasBand(panel.series[k])) DrawBand(panel.series[k], SeriesColour(panel.series[k], k));
  }
  const std::size_t count = panel.series.size();
  for (std::size_t k = 0; k < count; ++k) {
    DrawSeries(panel.series[k], SeriesColour(panel.series[k], k), LineWidth(k, count));
  }
  plcol0(kInk);
  plwidth(1.2);
  plsxax(8, 0);  // plain decimals up to 8 digits: no "(x10^-1)" beside the axis
  plsyax(8, 0);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pllab(panel.x_label.c_str(), panel.y_label.c_str(), "");
  plmtex("t", 1.2, 0.0, 0.0, panel.title.c_str());  // from the axes' left edge
  DrawLegend(panel);
}

bool HasPngCairo() {
  const char** menus = nullptr;
  const char** names = nullptr;
  PLINT count = 64;
  std::vector<const char*> menu(64), name(64);
  menus = menu.data();
  names = name.data();
  plgDevs(&menus, &names, &count);
  for (PLINT k = 0; k < count; ++k) {
    if (std::strcmp(names[k], "pngcairo") == 0) return true;
  }
  return false;
}

std::string ColumnName(const std::string& label) {
  std::string name;
  for (const char c : label) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    name += plain ? c : '_';
  }
  return name.empty() ? "series" : name;
}

std::string FormatNumber(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

}  // namespace

void AddPoint(PlotSeries& series, double x, double y) {
  series.x.push_back(x);
  series.y.push_back(y);
}

void AddPoint(PlotSeries& series, double x, double y, double low, double high) {
  AddPoint(series, x, y);
  series.low.push_back(low);
  series.high.push_back(high);
}

std::pair<double, double> PanelYRange(const PlotPanel& panel) {
  const Range y = panel.probability ? ProbabilityRange(panel.series, panel.y_min, panel.y_max)
                                    : AxisRange(panel.series, false, panel.y_min, panel.y_max);
  return {y.min, y.max};
}

void CheckPlotFigure(const PlotFigure& figure) {
  if (figure.panels.empty()) throw std::invalid_argument("plot figure without panels");
  if (figure.columns < 1) throw std::invalid_argument("plot figure: columns must be >= 1");
  if (figure.width < 200 || figure.width > 8192 || figure.height < 150 || figure.height > 8192) {
    throw std::invalid_argument("plot size outside 200..8192 x 150..8192 px");
  }
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const PlotPanel& panel = figure.panels[p];
    if (panel.series.empty()) throw std::invalid_argument(Where(p, nullptr) + ": no series");
    for (const PlotSeries& series : panel.series) CheckSeries(series, Where(p, &series));
    const Range x = AxisRange(panel.series, true, panel.x_min, panel.x_max);
    const Range y = AxisRange(panel.series, false, panel.y_min, panel.y_max);
    if (!(x.max > x.min) || !(y.max > y.min)) {
      throw std::invalid_argument(Where(p, nullptr) + ": empty axis range");
    }
  }
}

void WritePlotPng(const std::filesystem::path& path, const PlotFigure& figure) {
  CheckPlotFigure(figure);
  if (path.extension() != ".png") {
    throw std::invalid_argument("plot " + path.string() + " does not end in .png");
  }
  // PLplot keeps global state: one figure at a time.
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  if (!HasPngCairo()) {
    throw std::runtime_error("PLplot has no pngcairo device (install plplot-driver-cairo)");
  }
  const std::filesystem::path partial = PartialPath(path);
  PLINT stream = 0;
  plmkstrm(&stream);
  plsdev("pngcairo");
  plsfnam(partial.c_str());
  plspage(0.0, 0.0, figure.width, figure.height, 0, 0);
  SetUpColours();
  const int columns = std::min<int>(figure.columns, static_cast<int>(figure.panels.size()));
  const int rows = (static_cast<int>(figure.panels.size()) + columns - 1) / columns;
  plssub(columns, rows);
  plinit();
  // PLplot shrinks the text with the subpages; a little less here.
  plschr(0.0, rows > 1 || columns > 1 ? 1.35 : 1.1);
  for (const PlotPanel& panel : figure.panels) DrawPanel(panel, rows);
  plend1();
  if (!std::filesystem::exists(partial)) {
    throw std::runtime_error("PLplot did not write " + path.string());
  }
  CheckWrittenPng(partial, path);
  CommitPartial(partial, path);
}

std::string PlotTable(const PlotFigure& figure) {
  CheckPlotFigure(figure);
  std::string text = "# hush plot data (pgfplots table; nan: no point at this x)\n";
  std::set<double> xs;
  std::set<std::string> names{"x"};
  struct Column {
    std::string name;
    std::map<double, double> values;
  };
  std::vector<Column> columns;
  auto add_column = [&](const std::string& label, const PlotSeries& series,
                        const std::vector<double>& values) {
    std::string name = ColumnName(label);
    for (int k = 2; names.count(name) != 0; ++k) name = ColumnName(label) + "_" + std::to_string(k);
    names.insert(name);
    Column column{name, {}};
    for (std::size_t k = 0; k < series.x.size(); ++k) column.values[series.x[k]] = values[k];
    columns.push_back(std::move(column));
  };
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const PlotPanel& panel = figure.panels[p];
    text += "# panel " + std::to_string(p + 1) + ": " + panel.title + " (x: " + panel.x_label +
            ", y: " + panel.y_label + ")\n";
    for (const PlotSeries& series : panel.series) {
      xs.insert(series.x.begin(), series.x.end());
      add_column(series.label, series, series.y);
      if (!HasBand(series)) continue;
      add_column(series.label + "_low", series, series.low);
      add_column(series.label + "_high", series, series.high);
    }
  }
  text += "x";
  for (const Column& column : columns) {
    text += ' ';
    text += column.name;
  }
  text += "\n";
  for (const double x : xs) {
    text += FormatNumber(x);
    for (const Column& column : columns) {
      const auto found = column.values.find(x);
      text += ' ';
      text += found == column.values.end() ? std::string("nan") : FormatNumber(found->second);
    }
    text += "\n";
  }
  return text;
}

void WritePlotTable(const std::filesystem::path& path, const PlotFigure& figure) {
  WriteText(path, PlotTable(figure));
}

void WritePlot(const std::filesystem::path& png_path, const PlotFigure& figure) {
  WritePlotPng(png_path, figure);
  std::filesystem::path table = png_path;
  table.replace_extension(".dat");
  WritePlotTable(table, figure);
}

}  // namespace hush
