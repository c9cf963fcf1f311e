#include "render/offscreen_context.h"

#include <gtest/gtest.h>

#include "render/internal/gl_canvas.h"
#include "tests/render/render_fixture.h"

namespace hush {
namespace {

using testing::HasColour;

// A red square in the top-left quarter comes back at the top left: rows are
// image rows, not flipped.
void DrawQuarter(OffscreenContext& context, Sampling sampling, cv::Mat& image) {
  context.Begin(sampling);
  const Rgb white{255, 255, 255};
  internal::BeginCanvas(context.width(), context.height(), &white);
  internal::FillRect({0, 0, context.width() / 2.0, context.height() / 2.0}, Rgb{255, 0, 0});
  context.ReadBgr(image);
}

TEST(OffscreenContext, DrawsUprightInBothSamplings) {
  OffscreenContext context(64, 48, 4);
  for (const Sampling sampling : {Sampling::kSingle, Sampling::kMultisampled}) {
    cv::Mat image;
    DrawQuarter(context, sampling, image);
    ASSERT_EQ(image.cols, 64);
    ASSERT_EQ(image.rows, 48);
    EXPECT_TRUE(HasColour(image, {10, 10}, Rgb{255, 0, 0}, 0));
    EXPECT_TRUE(HasColour(image, {50, 10}, Rgb{255, 255, 255}, 0));
    EXPECT_TRUE(HasColour(image, {10, 40}, Rgb{255, 255, 255}, 0));
  }
}

TEST(OffscreenContext, MultisamplingSmoothsPolygonEdges) {
  OffscreenContext context(64, 64, 4);
  ASSERT_EQ(context.samples(), 4);
  auto distinct = [&](Sampling sampling) {
    context.Begin(sampling);
    const Rgb black{0, 0, 0};
    internal::BeginCanvas(64, 64, &black);
    // A triangle: its slanted edges are the test (discs have feathered rims).
    internal::FillConvex({{4, 4}, {60, 20}, {20, 60}}, Rgb{255, 255, 255});
    cv::Mat image;
    context.ReadBgr(image);
    std::vector<bool> seen(256, false);
    for (int y = 0; y < 64; ++y) {
      for (int x = 0; x < 64; ++x) seen[image.at<cv::Vec3b>(y, x)[0]] = true;
    }
    return std::count(seen.begin(), seen.end(), true);
  };
  EXPECT_EQ(distinct(Sampling::kSingle), 2);  // black and white only
  EXPECT_GT(distinct(Sampling::kMultisampled), 2);
}

TEST(GlCanvas, LinesAndDiscRimsAreFeathered) {
  OffscreenContext context(64, 64, 1);
  context.Begin(Sampling::kSingle);
  const Rgb black{0, 0, 0};
  internal::BeginCanvas(64, 64, &black);
  internal::FillDisc({20, 20}, 12, Rgb{255, 255, 255});
  internal::StrokePath({{5, 50}, {60, 58}}, false, 3.0, Rgb{255, 255, 255});
  cv::Mat image;
  context.ReadBgr(image);
  // Inside: white; far outside: black; on the rim and beside the line: grey.
  EXPECT_EQ(image.at<cv::Vec3b>(20, 20)[0], 255);
  EXPECT_EQ(image.at<cv::Vec3b>(20, 40)[0], 0);
  int grey = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const int v = image.at<cv::Vec3b>(y, x)[0];
      grey += v > 20 && v < 235 ? 1 : 0;
    }
  }
  EXPECT_GT(grey, 80);
}

TEST(GlCanvas, DashedLinesHaveGaps) {
  OffscreenContext context(200, 20, 1);
  context.Begin(Sampling::kSingle);
  const Rgb black{0, 0, 0};
  internal::BeginCanvas(200, 20, &black);
  internal::StrokePath({{0, 10}, {100, 10}, {200, 10}}, false, 4.0, Rgb{255, 255, 255}, 1.0,
                       internal::Stroke::kDashed);
  cv::Mat image;
  context.ReadBgr(image);
  // Along the line: dashes of 12 px and gaps of 8, through the middle vertex.
  int lit = 0, switches = 0;
  bool previous = true;
  for (int x = 0; x < 200; ++x) {
    const bool on = image.at<cv::Vec3b>(10, x)[0] > 128;
    lit += on ? 1 : 0;
    switches += on != previous ? 1 : 0;
    previous = on;
  }
  EXPECT_NEAR(lit, 200 * 12 / 20, 12);
  EXPECT_GE(switches, 18);
}

TEST(OffscreenContext, BackgroundIsCopiedIntoFrames) {
  OffscreenContext context(32, 24, 1);
  cv::Mat background(24, 32, CV_8UC3, cv::Scalar(10, 20, 30));
  background.at<cv::Vec3b>(2, 3) = {200, 100, 50};
  context.StoreBackground(background);
  context.Begin(Sampling::kSingle);
  context.DrawBackground();
  cv::Mat image;
  context.ReadBgr(image);
  EXPECT_EQ(cv::norm(image, background, cv::NORM_INF), 0.0);
  EXPECT_THROW(context.StoreBackground(cv::Mat(2, 2, CV_8UC3)), std::invalid_argument);
}

TEST(OffscreenContext, RefusesBadSizes) {
  EXPECT_THROW(OffscreenContext(0, 10), std::invalid_argument);
  EXPECT_THROW(OffscreenContext(10, 9000), std::invalid_argument);
  EXPECT_THROW(OffscreenContext(10, 10, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hush
