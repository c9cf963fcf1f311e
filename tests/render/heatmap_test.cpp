#include "render/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/fixture.h"
#include "tests/render/render_fixture.h"

namespace hush {
namespace {

using testing::KnownScene;
using testing::RecordOf;

double Luminance(cv::Vec3b bgr) { return 0.0722 * bgr[0] + 0.7152 * bgr[1] + 0.2126 * bgr[2]; }
double Luminance(Rgb rgb) { return Luminance(cv::Vec3b(rgb.b, rgb.g, rgb.r)); }

TEST(Viridis, RunsFromDarkPurpleToYellowGettingBrighter) {
  EXPECT_EQ(Viridis(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(Viridis(1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(Viridis(-1.0), Viridis(0.0));
  for (double t = 0.0; t < 1.0; t += 0.01)
    EXPECT_LT(Luminance(Viridis(t)), Luminance(Viridis(t + 0.01)));
}

TEST(RoundTicks, AreRoundAndCoverTheRange) {
  EXPECT_EQ(RoundTicks(1.0), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(RoundTicks(7.3), (std::vector<double>{0.0, 2.0, 4.0, 6.0}));
  EXPECT_EQ(RoundTicks(0.012).size(), 5u);  // 0, 0.0025, ..., 0.01
}

// The 16 cells of the known scene numbered row by row from the top.
TEST(OccupancyHeatmap, IntensityGrowsWithOccupancy) {
  const SceneSpec scene = KnownScene();
  // Cells 4..7 (the second row, all grass) get 1, 2, 3, 4 visits.
  std::vector<double> occupancy(16, 0.0);
  for (int k = 0; k < 4; ++k) occupancy[4 + k] = k + 1.0;
  const HeatmapOptions options{.width = 640, .height = 480, .cell_values = false};
  const cv::Mat image = RenderOccupancyHeatmap(scene, occupancy, options);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  std::vector<double> luminance;
  for (int cell = 4; cell < 8; ++cell) {
    const cv::Point2d centre = HeatmapPixelOf(scene, options, scene.grid->Centre(cell));
    luminance.push_back(Luminance(testing::At(image, centre)));
  }
  for (int k = 0; k + 1 < 4; ++k) EXPECT_LT(luminance[k] + 5.0, luminance[k + 1]) << "cell " << k;
  EXPECT_NEAR(luminance[3], Luminance(Viridis(1.0)), 25.0);
}

TEST(OccupancyHeatmap, HasAColourBarFromDarkToBright) {
  std::vector<double> occupancy(16, 0.0);
  occupancy[5] = 2.0;
  const cv::Mat image =
      RenderOccupancyHeatmap(KnownScene(), occupancy, {.width = 640, .height = 480});
  // The bar: a column on the right whose colour brightens from bottom to top.
  int best = -1;
  for (int x = 640 / 2; x < 640 && best < 0; ++x) {
    const cv::Vec3b top = image.at<cv::Vec3b>(480 / 4, x),
                    bottom = image.at<cv::Vec3b>(480 * 3 / 4, x);
    if (Luminance(top) > Luminance(bottom) + 60 && bottom[0] > bottom[1]) best = x;
  }
  EXPECT_GE(best, 640 / 2);
}

// Cells 0 (water) and 15 (mountain) of the known scene are terrain.
std::vector<bool> KnownTerrainCells() {
  std::vector<bool> terrain(16, false);
  terrain[0] = terrain[15] = true;
  return terrain;
}

// Pixels along the middle row of `cell`'s inner half.
std::vector<cv::Vec3b> CellRow(const cv::Mat& image, const SceneSpec& scene,
                               const HeatmapOptions& options, int cell) {
  const Box box = scene.grid->CellBox(cell);
  const double y = 0.5 * (box.min.y + box.max.y);
  const double quarter = 0.25 * (box.max.x - box.min.x);
  const double x0 = box.min.x + quarter, x1 = box.max.x - quarter;
  const cv::Point2d a = HeatmapPixelOf(scene, options, {x0, y});
  const cv::Point2d b = HeatmapPixelOf(scene, options, {x1, y});
  std::vector<cv::Vec3b> row;
  for (int x = static_cast<int>(a.x); x <= static_cast<int>(b.x); ++x) {
    row.push_back(image.at<cv::Vec3b>(static_cast<int>(a.y), x));
  }
  return row;
}

TEST(OccupancyHeatmap, NeverVisitedFreeCellsAreGreyAndHatchedNotAColourOfTheScale) {
  const SceneSpec scene = KnownScene();
  std::vector<double> occupancy(16, 0.0);
  occupancy[5] = 2.0;
  HeatmapOptions options{.width = 640, .height = 480, .cell_values = false};
  options.terrain_cells = KnownTerrainCells();
  const cv::Mat image = RenderOccupancyHeatmap(scene, occupancy, options);
  double darkest = 255.0, brightest = 0.0;
  for (const cv::Vec3b& bgr : CellRow(image, scene, options, 6)) {  // free, never visited
    EXPECT_LE(std::max({bgr[0], bgr[1], bgr[2]}) - std::min({bgr[0], bgr[1], bgr[2]}), 12)
        << "a never-visited cell is grey, not coloured: " << bgr;
    darkest = std::min(darkest, Luminance(bgr));
    brightest = std::max(brightest, Luminance(bgr));
  }
  EXPECT_GT(brightest - darkest, 25.0) << "hatched: lighter and darker lines";
  // The legend under the colour bar shows the same swatch: grey pixels right of the map.
  int grey = 0;
  for (int y = 480 * 3 / 4; y < 480; ++y) {
    for (int x = 640 * 3 / 4; x < 640; ++x) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(y, x);
      grey += bgr[0] == bgr[1] && bgr[1] == bgr[2] && bgr[0] > 140 && bgr[0] < 215;
    }
  }
  EXPECT_GT(grey, 40) << "no 'never visited' swatch in the legend";
}

// The robot's start is a solid ring, its goal a dashed outline (a circle
// goal does not look like the start), and the legend has both swatches.
TEST(OccupancyHeatmap, StartIsASolidRingGoalADashedOutlineBothInTheLegend) {
  const SceneSpec scene =
      KnownScene();  // robot b: start (2.5, 2.5) r 0.3, goal circle (0.5, 0.5) r 0.3
  HeatmapOptions options{.width = 640, .height = 480, .cell_values = false};
  options.robot = 1;
  const cv::Mat image = RenderOccupancyHeatmap(scene, std::vector<double>(16, 1.0), options);
  auto coloured_share = [&](Vec2 centre, double radius) {
    int coloured = 0;
    for (int k = 0; k < 360; ++k) {
      const double angle = k * std::numbers::pi / 180.0;
      const cv::Point2d p = HeatmapPixelOf(
          scene, options,
          {centre.x + radius * std::cos(angle), centre.y + radius * std::sin(angle)});
      coloured += testing::Near(testing::At(image, p), RobotColour(1), 50) ? 1 : 0;
    }
    return coloured / 360.0;
  };
  EXPECT_GT(coloured_share({2.5, 2.5}, 0.3), 0.9);  // solid
  const double goal = coloured_share({0.5, 0.5}, 0.3);
  EXPECT_GT(goal, 0.25);  // dashed: colour and gaps
  EXPECT_LT(goal, 0.8);
  // The legend's swatches, right of the map below the bar: the robot's colour there.
  int swatch = 0;
  for (int y = 480 * 3 / 4; y < 480; ++y) {
    for (int x = 640 * 3 / 4; x < 640; ++x) {
      swatch += testing::Near(image.at<cv::Vec3b>(y, x), RobotColour(1), 50) ? 1 : 0;
    }
  }
  EXPECT_GT(swatch, 20);
}

TEST(OccupancyHeatmap, TerrainCellsShowTheirTerrainWhateverTheirValue) {
  const SceneSpec scene = KnownScene();
  std::vector<double> visited(16, 0.0), empty(16, 0.0);
  visited[0] = visited[15] = 3.0;
  visited[5] = 1.0;
  empty[5] = 1.0;
  HeatmapOptions options{.width = 640, .height = 480, .max_value = 3.0, .cell_values = false};
  options.terrain_cells = KnownTerrainCells();
  const cv::Mat with_visits = RenderOccupancyHeatmap(scene, visited, options);
  const cv::Mat without = RenderOccupancyHeatmap(scene, empty, options);
  for (const int cell : {0, 15}) {
    EXPECT_EQ(CellRow(with_visits, scene, options, cell), CellRow(without, scene, options, cell))
        << "cell " << cell;
  }
  // Without the flags the same values colour those cells.
  options.terrain_cells.clear();
  const cv::Mat coloured = RenderOccupancyHeatmap(scene, visited, options);
  EXPECT_NE(CellRow(coloured, scene, options, 0), CellRow(without, scene, options, 0));
}

TEST(CellValueText, OneShortFormatBlankBelowTheThreshold) {
  EXPECT_EQ(CellValueText(0.44), "0.44");
  EXPECT_EQ(CellValueText(1.05), "1.05");
  EXPECT_EQ(CellValueText(0.0486), "0.05");
  EXPECT_EQ(CellValueText(12.34), "12.3");
  EXPECT_EQ(CellValueText(140.2), "140");
  for (const double tiny : {0.0, 1.86e-10, 5.59e-05, 0.000486, kBlankBelow * 0.99}) {
    EXPECT_EQ(CellValueText(tiny), "") << tiny;
  }
}

TEST(OccupancyHeatmap, RefusesBadInput) {
  const SceneSpec scene = KnownScene();
  EXPECT_THROW(RenderOccupancyHeatmap(scene, std::vector<double>(15, 0.0)), std::invalid_argument);
  std::vector<double> negative(16, 0.0);
  negative[3] = -1.0;
  EXPECT_THROW(RenderOccupancyHeatmap(scene, negative), std::invalid_argument);
  std::vector<double> nan(16, 0.0);
  nan[3] = std::nan("");
  EXPECT_THROW(RenderOccupancyHeatmap(scene, nan), std::invalid_argument);
  HeatmapOptions flags;
  flags.terrain_cells.assign(15, false);
  EXPECT_THROW(RenderOccupancyHeatmap(scene, std::vector<double>(16, 0.0), flags),
               std::invalid_argument);
  SceneSpec gridless = scene;
  gridless.grid.reset();
  EXPECT_THROW(RenderOccupancyHeatmap(gridless, std::vector<double>(16, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(RenderOccupancyHeatmap(scene, std::vector<double>(16, 0.0), {.robot = 2}),
               std::invalid_argument);
}

TEST(OccupancyHeatmap, WritesAPng) {
  const testing::TempDir dir;
  WriteOccupancyHeatmap(dir.path() / "h.png", KnownScene(), std::vector<double>(16, 1.0),
                        {.width = 300, .height = 200, .title = "pi_MD, a", .robot = 0});
  const cv::Mat read = cv::imread((dir.path() / "h.png").string());
  EXPECT_EQ(read.cols, 300);
  EXPECT_EQ(read.rows, 200);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(VisitedOccupancy, CountsEpochsInEachCellPerEpisode) {
  const CellGrid grid{{{0, 0}, {4, 4}}, 4, 4};
  // Robot 0 starts two epochs in cell 12 (bottom left) and one in cell 13.
  EpisodeRecord one = RecordOf({{{0.5, 0.5}, {3.5, 3.5}}});
  one.epochs = {{0, 0, {{0.5, 0.5}, {3.5, 3.5}, {0.5, 0.5}, {3.5, 3.5}}, {1}},
                {1, 60, {{0.6, 0.4}, {3.5, 3.5}, {0.5, 0.5}, {3.5, 3.5}}, {1}},
                {2, 120, {{1.5, 0.5}, {3.5, 3.5}, {0.5, 0.5}, {2.5, 3.5}}, {1}}};
  EpisodeRecord two = one;
  two.epochs.resize(1);
  const std::vector<EpisodeRecord> records{one, two};
  const std::vector<double> visits = VisitedOccupancy(grid, records, 0);
  EXPECT_DOUBLE_EQ(visits[12], 1.5);
  EXPECT_DOUBLE_EQ(visits[13], 0.5);
  EXPECT_DOUBLE_EQ(std::accumulate(visits.begin(), visits.end(), 0.0), 2.0);
  EXPECT_DOUBLE_EQ(VisitedOccupancy(grid, records, 1)[3], 1.5);
  EXPECT_THROW(VisitedOccupancy(grid, records, 2), std::invalid_argument);
  EXPECT_THROW(VisitedOccupancy(grid, {}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hush
