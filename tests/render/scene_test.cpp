#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "render/colour.h"
#include "tests/render/render_fixture.h"

namespace hush {
namespace {

using testing::At;
using testing::HasColour;
using testing::KnownScene;
using testing::Near;
using testing::RecordOf;

const std::vector<Vec2> kStarts{{1.5, 1.5}, {2.5, 2.5}};

TEST(SceneRenderer, KnownSceneHasItsColoursWhereExpected) {
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480});
  const cv::Mat image = renderer.Render(RecordOf({kStarts}), 0, {});
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({1.5, 1.5}), RobotColour(0)));
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({2.5, 2.5}), RobotColour(1)));
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({0.4, 3.6}), kWaterColour));
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({3.6, 0.4}), kMountainColour));
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({1.3, 3.3}), kGrassColour));
}

// The centroid and area of the pixels of exactly `colour` inside `box`.
struct Blob {
  cv::Point2d centre;
  double area = 0.0;
};
Blob FindBlob(const cv::Mat& image, Rgb colour, const cv::Rect& box) {
  Blob blob;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!Near(image.at<cv::Vec3b>(y, x), colour, 2)) continue;
      blob.centre += cv::Point2d(x + 0.5, y + 0.5);
      blob.area += 1.0;
    }
  }
  if (blob.area > 0) blob.centre /= blob.area;
  return blob;
}

TEST(SceneRenderer, RobotIsADiscOfItsRadiusAtItsPose) {
  SceneRenderer renderer(KnownScene(), {.width = 800, .height = 600, .trails = false});
  const EpisodeRecord record = RecordOf({kStarts, {{1.2, 2.1}, {2.5, 2.5}}});
  const double scale = renderer.pixels_per_metre();
  for (int frame = 0; frame < 2; ++frame) {
    const Vec2 pose = record.Pose(frame, 0);
    const cv::Point2d expected = renderer.PixelOf(pose);
    const cv::Mat image = renderer.Render(record, frame, {});
    const int reach = static_cast<int>(0.6 * scale);
    const Blob blob =
        FindBlob(image, RobotColour(0),
                 cv::Rect(static_cast<int>(expected.x) - reach,
                          static_cast<int>(expected.y) - reach, 2 * reach, 2 * reach));
    EXPECT_NEAR(blob.centre.x, expected.x, 1.0) << "frame " << frame;
    EXPECT_NEAR(blob.centre.y, expected.y, 1.0) << "frame " << frame;
    // The fill inside the outline: the disc less a pixel or two of edge.
    const double disc = std::numbers::pi * std::pow(0.4 * scale, 2);
    EXPECT_GT(blob.area, 0.8 * disc);
    EXPECT_LT(blob.area, 1.02 * disc);
  }
  // y up in the world is up in the picture.
  EXPECT_LT(renderer.PixelOf({1, 3}).y, renderer.PixelOf({1, 1}).y);
}

TEST(SceneRenderer, GhostsShowBeliefsInTheBelieversColour) {
  // Robot a believes b at (0.5, 2.5); b believes a at (3.5, 1.5).
  const std::vector<Vec2> believed{{1.5, 1.5}, {0.5, 2.5}, {3.5, 1.5}, {2.5, 2.5}};
  const EpisodeRecord record = RecordOf({kStarts}, believed, {0});
  SceneRenderer with(KnownScene(), {.width = 640, .height = 480});
  SceneRenderer without(KnownScene(), {.width = 640, .height = 480, .ghosts = false});
  const cv::Mat shown = with.Render(record, 0, {});
  const cv::Mat hidden = without.Render(record, 0, {});
  // Between the ghost's rim and its centre dot: grass tinted by the believer.
  const cv::Point2d ghost_of_b = with.PixelOf({0.5 + 0.2, 2.5});
  EXPECT_TRUE(HasColour(hidden, ghost_of_b, kGrassColour));
  const cv::Vec3b tinted = At(shown, ghost_of_b);
  EXPECT_FALSE(Near(tinted, kGrassColour, 10));
  EXPECT_GT(tinted[2], kGrassColour.r + 10);  // a is red
  const cv::Vec3b tinted_by_b = At(shown, with.PixelOf({3.5 - 0.17, 1.5}));
  EXPECT_GT(tinted_by_b[0], kGrassColour.b + 10);  // b is purple
}

// Pixels inside `box` within 6 of `colour`.
int CountNear(const cv::Mat& image, Rgb colour, const cv::Rect& box) {
  int count = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x)
      count += Near(At(image, {x + 0.5, y + 0.5}), colour, 6);
  }
  return count;
}

cv::Rect Inside(const SceneRenderer& renderer, Vec2 low, Vec2 high) {
  const cv::Point2d a = renderer.PixelOf(low), b = renderer.PixelOf(high);
  return cv::Rect(
      cv::Point(static_cast<int>(std::min(a.x, b.x)), static_cast<int>(std::min(a.y, b.y))),
      cv::Point(static_cast<int>(std::max(a.x, b.x)), static_cast<int>(std::max(a.y, b.y))));
}

TEST(SceneRenderer, GoalsCarryAFlagOfTheirRobotsColour) {
  // Robots far from the goals, no trails: in a goal's interior only its
  // flag's pennant is the robot's colour itself (the fill is translucent).
  const EpisodeRecord record = RecordOf({kStarts});
  SceneSpec scene = KnownScene();
  SceneRenderer with(scene, {.width = 640, .height = 480, .trails = false});
  scene.goals.clear();
  SceneRenderer without(scene, {.width = 640, .height = 480, .trails = false});
  const cv::Rect goal_a = Inside(with, {3.05, 3.05}, {3.95, 3.95});
  const cv::Rect goal_b = Inside(with, {0.3, 0.3}, {0.7, 0.7});
  const cv::Mat shown = with.Render(record, 0, {});
  const cv::Mat plain = without.Render(record, 0, {});
  EXPECT_GT(CountNear(shown, RobotColour(0), goal_a), 40);
  EXPECT_GT(CountNear(shown, RobotColour(1), goal_b), 40);
  EXPECT_EQ(CountNear(plain, RobotColour(0), goal_a), 0);
  EXPECT_EQ(CountNear(plain, RobotColour(1), goal_b), 0);
}

TEST(SceneRenderer, GhostsAreARingAroundTheImaginedRobotsColour) {
  // a imagines b at (0.5, 2.5): a's (red) tint on the ring's inside, b's
  // colour at the centre, which a solid disc of a's colour would not have.
  const std::vector<Vec2> believed{{1.5, 1.5}, {0.5, 2.5}, {3.5, 1.5}, {2.5, 2.5}};
  const EpisodeRecord record = RecordOf({kStarts}, believed, {0});
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480});
  const cv::Mat image = renderer.Render(record, 0, {});
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({0.5, 2.5}), RobotColour(1), 40));
  EXPECT_TRUE(HasColour(image, renderer.PixelOf({3.5, 1.5}), RobotColour(0), 40));
}

TEST(SceneRenderer, AGhostWhereItsRobotIsStaysVisible) {
  // a imagines b exactly where b is: a's dashed ring is drawn over b's disc.
  const std::vector<Vec2> believed{{1.5, 1.5}, {2.5, 2.5}, {1.5, 1.5}, {2.5, 2.5}};
  const EpisodeRecord record = RecordOf({kStarts}, believed, {0});
  auto ring_pixels = [&](bool ghosts) {
    SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480, .ghosts = ghosts});
    const cv::Mat image = renderer.Render(record, 0, {});
    int red = 0;
    for (int k = 0; k < 360; ++k) {
      const double angle = k * std::numbers::pi / 180.0;
      const cv::Point2d p =
          renderer.PixelOf({2.5 + 0.3 * std::cos(angle), 2.5 + 0.3 * std::sin(angle)});
      red += Near(At(image, p), RobotColour(0), 60) ? 1 : 0;
    }
    return red;
  };
  EXPECT_EQ(ring_pixels(false), 0);
  EXPECT_GT(ring_pixels(true), 60);  // the dashes, about half the circle
}

TEST(SceneRenderer, LabelsOfTouchingRobotsAvoidEachOtherAndTheContactMark) {
  // a (0.4 m) and b (0.3 m) touch side by side, and then one above the other.
  for (const std::vector<Vec2>& poses :
       {std::vector<Vec2>{{1.6, 2.0}, {2.3, 2.0}}, std::vector<Vec2>{{2.0, 1.6}, {2.0, 2.3}}}) {
    EpisodeRecord record = RecordOf({poses});
    PhysicsEvent contact;
    contact.kind = EventKind::kRobotContact;
    contact.position = poses[0];
    contact.other_position = poses[1];
    record.events = {contact};
    SceneSpec scene = KnownScene();
    scene.physics.robots[0].name = "first robot";  // wider than the gap between the centres
    scene.physics.robots[1].name = "second robot";
    SceneRenderer renderer(scene, {.width = 640, .height = 480, .trails = false});
    const std::vector<cv::Rect2d> labels = renderer.LabelBoxes(record, 0);
    ASSERT_EQ(labels.size(), 2u);
    EXPECT_EQ((labels[0] & labels[1]).area(), 0.0) << labels[0] << " " << labels[1];
    const cv::Point2d mark = renderer.PixelOf(0.5 * (poses[0] + poses[1]));
    const double near = 0.1 * renderer.pixels_per_metre();
    const cv::Rect2d around(mark.x - near, mark.y - near, 2 * near, 2 * near);
    for (const cv::Rect2d& label : labels) {
      EXPECT_EQ((label & around).area(), 0.0) << label;
      EXPECT_GT(label.width, 50.0);
    }
    // The mark is drawn over the robots' discs.
    EXPECT_TRUE(HasColour(renderer.Render(record, 0, {}), mark, Rgb{225, 45, 45}, 30));
  }
}

// Pixels on the segment between the robots (outside both discs) that are
// near `colour`, out of those sampled.
int OnLink(const SceneRenderer& renderer, const cv::Mat& image, Rgb colour, int* sampled) {
  int hits = 0;
  *sampled = 0;
  for (double t = 0.3; t <= 0.7; t += 0.005, ++*sampled) {
    const cv::Point2d p = renderer.PixelOf({1.5 + t, 1.5 + t});
    hits += Near(At(image, p), colour, 40) ? 1 : 0;
  }
  return hits;
}

TEST(SceneRenderer, LinkIsSolidWhenUpAndBrokenWhenDown) {
  const std::vector<Vec2> believed{{1.5, 1.5}, {2.5, 2.5}, {1.5, 1.5}, {2.5, 2.5}};
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480, .trails = false});
  int sampled = 0;
  const cv::Mat up = renderer.Render(RecordOf({kStarts}, believed, {1}), 0, {});
  EXPECT_EQ(OnLink(renderer, up, kGrassColour, &sampled), 0);
  const cv::Mat down = renderer.Render(RecordOf({kStarts}, believed, {0}), 0, {});
  const int grass = OnLink(renderer, down, kGrassColour, &sampled);
  const int red = OnLink(renderer, down, Rgb{225, 45, 45}, &sampled);
  // Dashes and gaps, each a good part of the line.
  EXPECT_GT(grass, sampled / 5);
  EXPECT_GT(red, sampled / 5);
}

// Every frame of an epoch draws the link its decision step saw at the
// epoch's start, until the next epoch begins.
TEST(SceneRenderer, LinkIsTheOneOfTheEpochsStart) {
  const std::vector<Vec2> believed{{1.5, 1.5}, {2.5, 2.5}, {1.5, 1.5}, {2.5, 2.5}};
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480, .trails = false});
  EpisodeRecord record = RecordOf({kStarts, kStarts, kStarts}, believed, {1});
  record.epochs.push_back({1, 2, believed, {0}});  // the second epoch begins at step 2, down
  int sampled = 0;
  EXPECT_EQ(OnLink(renderer, renderer.Render(record, 1, {}), kGrassColour, &sampled), 0);
  EXPECT_GT(OnLink(renderer, renderer.Render(record, 2, {}), kGrassColour, &sampled), sampled / 5);
}

TEST(SceneRenderer, MarksWhereARobotHitWaterOrAnother) {
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480, .trails = false});
  EpisodeRecord record = RecordOf({kStarts, kStarts});
  const Rgb cross{225, 45, 45};
  const cv::Point2d at = renderer.PixelOf({1.2, 2.3});
  PhysicsEvent event;
  event.kind = EventKind::kWaterEntry;
  event.step = 1;
  event.position = {1.2, 2.3};
  record.events = {event};
  // Shown from the frame of its step on.
  EXPECT_TRUE(HasColour(renderer.Render(record, 0, {}), at, kGrassColour));
  EXPECT_TRUE(HasColour(renderer.Render(record, 1, {}), at, cross, 30));
  // A contact: at the middle of the two centres.
  event.kind = EventKind::kRobotContact;
  event.step = 0;
  event.position = {1.2, 1.8};
  event.other_position = {1.2, 2.8};
  record.events = {event};
  EXPECT_TRUE(HasColour(renderer.Render(record, 0, {}), at, cross, 30));
}

TEST(SceneRenderer, RendersTheSameOnSeveralThreads) {
  const std::vector<Vec2> believed{{1.5, 1.5}, {0.5, 2.5}, {3.5, 1.5}, {2.5, 2.5}};
  const EpisodeRecord record = RecordOf({kStarts, {{1.6, 1.6}, {2.4, 2.4}}}, believed, {0});
  const cv::Mat alone = SceneRenderer(KnownScene()).Render(record, 1, {"w"});
  std::vector<cv::Mat> images(2);
  std::vector<std::thread> threads;
  for (cv::Mat& image : images) {
    threads.emplace_back([&record, &image] {
      SceneRenderer renderer(KnownScene());
      for (int k = 0; k < 20; ++k) image = renderer.Render(record, k % 2, {"w"});
      image = renderer.Render(record, 1, {"w"});
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const cv::Mat& image : images) EXPECT_EQ(cv::norm(image, alone, cv::NORM_INF), 0.0);
}

TEST(SceneRenderer, TitleNamesTheCaption) {
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 480});
  const EpisodeRecord record = RecordOf({kStarts});
  const cv::Mat plain = renderer.Render(record, 0, {});
  const cv::Mat titled = renderer.Render(record, 0, {"world", "pi_MD", "none", "success"});
  const cv::Rect title(0, 0, 640, 30);
  EXPECT_GT(cv::norm(plain(title), titled(title), cv::NORM_L1), 1000.0);
  const cv::Rect map(0, 60, 400, 400);
  EXPECT_EQ(cv::norm(plain(map), titled(map), cv::NORM_INF), 0.0);
}

TEST(SceneRenderer, SameInputSamePicture) {
  const std::vector<Vec2> believed{{1.5, 1.5}, {0.5, 2.5}, {3.5, 1.5}, {2.5, 2.5}};
  const EpisodeRecord record = RecordOf({kStarts, {{1.6, 1.6}, {2.4, 2.4}}}, believed, {0});
  SceneRenderer a(KnownScene()), b(KnownScene());
  const Caption caption{"w", "p", "c", "o"};
  EXPECT_EQ(cv::norm(a.Render(record, 1, caption), b.Render(record, 1, caption), cv::NORM_INF),
            0.0);
}

TEST(SceneRenderer, RefusesRecordsThatDoNotFit) {
  SceneRenderer renderer(KnownScene(), {.width = 320, .height = 240});
  EXPECT_THROW(renderer.Render(RecordOf({{{1, 1}}}), 0, {}), std::invalid_argument);
  EXPECT_THROW(renderer.Render(RecordOf({kStarts}), 1, {}), std::invalid_argument);
  EXPECT_THROW(renderer.Render(RecordOf({kStarts}, {{1, 1}}, {0}), 0, {}), std::invalid_argument);
  EpisodeRecord short_poses = RecordOf({kStarts});
  short_poses.poses.pop_back();
  EXPECT_THROW(renderer.Render(short_poses, 0, {}), std::invalid_argument);
}

TEST(SceneRenderer, RefusesBadScenesAndSizes) {
  SceneSpec scene = KnownScene();
  scene.goals.pop_back();
  EXPECT_THROW(SceneRenderer(scene, {}), std::invalid_argument);
  EXPECT_THROW(SceneRenderer(KnownScene(), {.width = 100}), std::invalid_argument);
  scene = KnownScene();
  scene.grid->rows = 0;
  EXPECT_THROW(SceneRenderer(scene, {}), std::invalid_argument);
}

}  // namespace
}  // namespace hush
