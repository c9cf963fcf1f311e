#include "render/plot.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "tests/fixture.h"

namespace hush {
namespace {

PlotFigure SuccessFigure() {
  const std::vector<double> q{0.0, 0.5, 1.0};
  PlotPanel panel{.title = "success versus q", .x_label = "q", .y_label = "success rate"};
  panel.series = {{"pi_base grid", q, {0.5, 0.7, 0.97}, {0.45, 0.65, 0.95}, {0.55, 0.75, 0.99}},
                  {"pi_MD grid", q, {0.9, 0.92, 0.95}, {}, {}, LineStyle::kDashed}};
  panel.y_min = 0.0;
  panel.y_max = 1.0;
  return {{panel}};
}

TEST(WritePlot, PngHasTheSizeAndIsNotBlank) {
  const testing::TempDir dir;
  PlotFigure figure = SuccessFigure();
  figure.width = 640;
  figure.height = 400;
  WritePlot(dir.path() / "success.png", figure);
  const cv::Mat image = cv::imread((dir.path() / "success.png").string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 400);
  // Not blank: ink (axes, text) and the first series' blue are there.
  int ink = 0, blue = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      ink += p[0] < 100 && p[1] < 100 && p[2] < 100 ? 1 : 0;
      blue += p[0] > 150 && p[2] < 80 && p[1] > 90 && p[1] < 150 ? 1 : 0;
    }
  }
  EXPECT_GT(ink, 2000);
  EXPECT_GT(blue, 300);
  // The table beside it, and nothing else.
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "success.dat"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

std::string Bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(WritePlot, SameFigureSameBytes) {
  const testing::TempDir dir;
  WritePlot(dir.path() / "a.png", SuccessFigure());
  WritePlot(dir.path() / "b.png", SuccessFigure());
  EXPECT_EQ(Bytes(dir.path() / "a.png"), Bytes(dir.path() / "b.png"));
  EXPECT_EQ(Bytes(dir.path() / "a.dat"), Bytes(dir.path() / "b.dat"));
}

TEST(WritePlot, TwoPanelsAndNoLegend) {
  const testing::TempDir dir;
  PlotFigure figure = SuccessFigure();
  figure.panels.push_back(figure.panels[0]);
  figure.panels[1].legend = LegendPlace::kNone;
  figure.height = 800;
  WritePlotPng(dir.path() / "two.png", figure);
  EXPECT_EQ(cv::imread((dir.path() / "two.png").string()).rows, 800);
}

TEST(PlotTable, IsAPgfplotsTableWithNanWhereASeriesHasNoPoint) {
  PlotFigure figure = SuccessFigure();
  figure.panels[0].series[1].x = {0.0, 0.25, 1.0};
  const std::string table = PlotTable(figure);
  std::istringstream lines(table);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], "x pi_base_grid pi_base_grid_low pi_base_grid_high pi_MD_grid");
  EXPECT_EQ(rows[1], "0 0.5 0.45 0.55 0.9");
  EXPECT_EQ(rows[2], "0.25 nan nan nan 0.92");
  EXPECT_EQ(rows[3], "0.5 0.7 0.65 0.75 nan");
  EXPECT_EQ(rows[4], "1 0.97 0.95 0.99 0.95");
}

TEST(PlotTable, MakesColumnNamesUnique) {
  PlotFigure figure = SuccessFigure();
  figure.panels[0].series[1].label = "pi base grid";
  const std::string table = PlotTable(figure);
  EXPECT_NE(table.find("pi_base_grid_high pi_base_grid_2\n"), std::string::npos) << table;
}

TEST(CheckPlotFigure, NamesWhatIsWrong) {
  auto message = [](const PlotFigure& figure) {
    try {
      CheckPlotFigure(figure);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(PlotFigure{}), "plot figure without panels");
  PlotFigure sizes = SuccessFigure();
  sizes.panels[0].series[1].y.pop_back();
  EXPECT_EQ(message(sizes), "plot panel 1, series \"pi_MD grid\": 3 x and 2 y values");
  PlotFigure nan = SuccessFigure();
  nan.panels[0].series[0].high[1] = std::nan("");
  EXPECT_EQ(message(nan), "plot panel 1, series \"pi_base grid\": high[1] is not finite");
  PlotFigure inverted = SuccessFigure();
  inverted.panels[0].series[0].low[2] = 1.0;
  EXPECT_EQ(message(inverted), "plot panel 1, series \"pi_base grid\": low[2] > high");
  PlotFigure range = SuccessFigure();
  range.panels[0].y_max = -1.0;
  EXPECT_EQ(message(range), "plot panel 1: empty axis range");
  const testing::TempDir dir;
  EXPECT_THROW(WritePlotPng(dir.path() / "p.svg", SuccessFigure()), std::invalid_argument);
  EXPECT_THROW(WritePlotPng(dir.path() / "p.png", sizes), std::invalid_argument);
}

}  // namespace
}  // namespace hush

namespace hush {
namespace {

PlotPanel ProbabilityPanel(std::vector<double> y, std::vector<double> low,
                           std::vector<double> high) {
  PlotSeries s;
  s.label = "success";
  s.x = {0.0, 0.5, 1.0};
  s.y = std::move(y);
  s.low = std::move(low);
  s.high = std::move(high);
  PlotPanel panel;
  panel.series = {s};
  panel.probability = true;
  return panel;
}

TEST(PanelYRange, AProbabilityAxisSpansTheDataAndItsBandsNotZeroToOne) {
  const auto [low, high] =
      PanelYRange(ProbabilityPanel({0.95, 0.97, 0.99}, {0.93, 0.95, 0.98}, {0.97, 0.98, 1.0}));
  const double room = 0.04 * (1.0 - 0.93);
  EXPECT_NEAR(low, 0.93 - room, 1e-12);
  EXPECT_NEAR(high, 1.0 + room, 1e-12);
}

TEST(PanelYRange, AFlatProbabilityKeepsAVisibleSpanInsideZeroToOne) {
  for (const double p : {0.0, 0.5, 1.0}) {
    const auto [low, high] = PanelYRange(ProbabilityPanel({p, p, p}, {p, p, p}, {p, p, p}));
    const double room = 0.04 * kMinProbabilitySpan;
    EXPECT_NEAR(high - low, kMinProbabilitySpan + 2.0 * room, 1e-12) << p;
    EXPECT_GE(low, -room - 1e-12) << p;
    EXPECT_LE(high, 1.0 + room + 1e-12) << p;
  }
}

TEST(PanelYRange, GivenEndsWinAndOtherAxesAreTheData) {
  PlotPanel panel = ProbabilityPanel({0.5, 0.6, 0.7}, {0.4, 0.5, 0.6}, {0.6, 0.7, 0.8});
  panel.y_min = 0.0;
  panel.y_max = 1.0;
  EXPECT_EQ(PanelYRange(panel), std::make_pair(0.0, 1.0));
  panel = ProbabilityPanel({2.0, 3.0, 4.0}, {}, {});
  panel.probability = false;
  EXPECT_NEAR(PanelYRange(panel).first, 2.0 - 0.08, 1e-12);
  EXPECT_NEAR(PanelYRange(panel).second, 4.0 + 0.08, 1e-12);
}

}  // namespace
}  // namespace hush
