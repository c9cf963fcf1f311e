#include "render/text.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace hush {
namespace {

// Pixels that differ from the blank image, and their bounding box.
cv::Rect Changed(const cv::Mat& image, const cv::Mat& blank, int* count) {
  cv::Mat difference;
  cv::absdiff(image, blank, difference);
  cv::Mat gray;
  cv::extractChannel(difference, gray, 0);
  std::vector<cv::Point> points;
  cv::findNonZero(gray, points);
  *count = static_cast<int>(points.size());
  return points.empty() ? cv::Rect() : cv::boundingRect(points);
}

TEST(TextPainter, DrawsWhereTheLabelIs) {
  const TextPainter painter;
  const cv::Mat blank(120, 400, CV_8UC3, cv::Scalar::all(255));
  cv::Mat image = blank.clone();
  painter.Draw(image, "robot1 Ünïcode", {20, 70}, 32, Rgb{0, 0, 0});
  int count = 0;
  const cv::Rect box = Changed(image, blank, &count);
  const cv::Size size = painter.Measure("robot1 Ünïcode", 32);
  EXPECT_GT(count, 300);
  // The ink sits on the baseline at x = 20, about as wide and tall as measured.
  EXPECT_NEAR(box.x, 20, 4);
  EXPECT_NEAR(box.width, size.width, 6);
  EXPECT_LE(box.y + box.height, 70 + 10);
  EXPECT_GE(box.y, 70 - size.height - 6);
  // Anti-aliased: grey levels between ink and paper.
  bool grey = false;
  for (int y = box.y; y < box.y + box.height && !grey; ++y) {
    for (int x = box.x; x < box.x + box.width && !grey; ++x) {
      const int v = image.at<cv::Vec3b>(y, x)[0];
      grey = v > 40 && v < 215;
    }
  }
  EXPECT_TRUE(grey);
}

TEST(TextPainter, SpritesBlendLikeDrawing) {
  const TextPainter painter(FontWeight::kBold);
  const cv::Mat blank(60, 200, CV_8UC3, cv::Scalar(40, 80, 120));
  cv::Mat drawn = blank.clone(), blended = blank.clone();
  painter.Draw(drawn, "t = 5.5 s", {10, 40}, 24, Rgb{250, 250, 250});
  BlendSprite(blended, painter.Rasterize("t = 5.5 s", 24), {10, 40}, Rgb{250, 250, 250});
  int count = 0;
  Changed(blended, blank, &count);
  EXPECT_GT(count, 100);
  EXPECT_LE(cv::norm(drawn, blended, cv::NORM_INF), 3.0);
}

TEST(TextPainter, FitHeightShrinksLongTextToTheWidth) {
  const TextPainter painter;
  const std::string text = "paper_two_agent_continuous    policy: pi_MD";
  EXPECT_EQ(painter.FitHeight("ab", 20, 500), 20);
  const int fitted = painter.FitHeight(text, 30, 200);
  EXPECT_LT(fitted, 30);
  EXPECT_LE(painter.Measure(text, fitted).width, 200 + 2);
  EXPECT_EQ(painter.FitHeight(text, 30, 1, 8), 8);
}

TEST(TextCache, KeepsSpritesByTextAndHeight) {
  const TextPainter painter;
  TextCache cache(painter, 2);
  const TextSprite& first = cache.Get("a", 20);
  EXPECT_EQ(&first, &cache.Get("a", 20));
  EXPECT_NE(cache.Get("a", 30).coverage.rows, first.coverage.rows);
}

}  // namespace
}  // namespace hush
