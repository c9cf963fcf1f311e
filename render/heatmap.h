// Occupancy heatmaps (the paper's appendix D figures): one agent's occupancy
// measure x(s) over the cells of the grid abstraction, drawn over the
// terrain in viridis with a labelled colour bar. And the same measure
// estimated from recorded physics episodes: where a robot actually was.
// One convention for both: a free cell never visited (value 0) is grey and
// hatched, "never visited" in the legend under the colour bar; terrain cells
// (mountain, water) show their terrain whatever their value; a cell's value
// is printed as NumberText gives it, blank below kBlankBelow (the legend
// says so).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "render/scene.h"

namespace hush {

struct HeatmapOptions {
  int width = 960;                                 // px, 160..8192
  int height = 760;                                // px, 120..8192
  int samples = 4;                                 // anti-aliasing samples per pixel, 1..16
  std::string title{};                             // e.g. "pi_MD, robot1"
  std::string bar_label = "expected visits x(s)";  // colour-bar label
  double max_value = 0.0;   // top of the colour scale (>= 0); 0: the largest value
  int robot = -1;           // robot whose start and goal are outlined; -1: none
  bool cell_values = true;  // print visited cells' values when the cells are large enough
  // Per cell (numbered as CellGrid), whether it is terrain (mountain or
  // water): drawn as terrain, not coloured. Empty: no cell is.
  std::vector<bool> terrain_cells{};
};

// Cell values below this are not printed (the colour still shows them).
inline constexpr double kBlankBelow = 0.005;

// A cell's value as printed: two decimals below 10, one below 100, none
// above ("0.44", "1.05", "12.3", "140"); empty below kBlankBelow.
std::string CellValueText(double value);

// The heatmap of `occupancy` (one value per cell of scene.grid, numbered as
// CellGrid: row 0 at the top), 8-bit BGR, options.width x options.height.
// Throws std::invalid_argument when scene.grid is not set, the value count
// differs from its cell count, a value is negative or not finite, the
// options are out of range, options.robot is not a robot of the scene, or
// options.terrain_cells is neither empty nor one flag per cell.
cv::Mat RenderOccupancyHeatmap(const SceneSpec& scene, const std::vector<double>& occupancy,
                               const HeatmapOptions& options = {});

// Where a world point (m) lands in that heatmap (px, x right, y down).
cv::Point2d HeatmapPixelOf(const SceneSpec& scene, const HeatmapOptions& options, Vec2 point);

// The same written as a PNG (temp + rename); throws also what WritePng throws.
void WriteOccupancyHeatmap(const std::filesystem::path& path, const SceneSpec& scene,
                           const std::vector<double>& occupancy,
                           const HeatmapOptions& options = {});

// Robot `robot`'s occupancy over `grid` in recorded episodes: for each cell,
// the number of decision epochs that began with the robot there (its own
// observed position, EpochEntry::believed[robot * n + robot]), averaged over
// the records, the counterpart of x(s) of the grid game. Throws
// std::invalid_argument on no records, a bad robot index or a malformed
// record (CheckRecord).
std::vector<double> VisitedOccupancy(const CellGrid& grid, std::span<const EpisodeRecord> records,
                                     int robot);

// Round tick values for an axis from 0 to `top` (> 0): 0, s, 2 s, ... <= top
// with s 1, 2, 2.5 or 5 times a power of ten, about `count` of them.
std::vector<double> RoundTicks(double top, int count = 5);

}  // namespace hush
