#include "sim/line_of_sight.h"

#include <gtest/gtest.h>

#include <memory>

namespace hush {
namespace {

// Two robots 6 m apart on the line y = 5, and whatever terrain is given.
PhysicsSpec Pair(std::vector<TerrainSpec> terrain, std::vector<Vec2> extra_robots = {}) {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  spec.terrain = std::move(terrain);
  std::vector<Vec2> starts = {{2, 5}, {8, 5}};
  starts.insert(starts.end(), extra_robots.begin(), extra_robots.end());
  for (Vec2 start : starts) {
    RobotSpec robot;
    robot.name = std::string(1, static_cast<char>('a' + spec.robots.size()));
    robot.start = start;
    spec.robots.push_back(robot);
  }
  return spec;
}

bool Link(const PhysicsSpec& spec, double range = 10.0) {
  const PhysicsWorld world(spec);
  LineOfSightChannel channel({.range = range});
  return channel.LinkUp(0, world, RobotId{0}, RobotId{1});
}

TEST(LineOfSight, ClearInTheOpen) { EXPECT_TRUE(Link(Pair({}))); }

TEST(LineOfSight, BlockedByAMountainBetween) {
  EXPECT_FALSE(Link(Pair({{TerrainKind::kMountain, Box{{4.5, 4}, {5.5, 6}}}})));
  EXPECT_FALSE(Link(Pair({{TerrainKind::kMountain, Circle{{5, 5.3}, 0.5}}})));
}

TEST(LineOfSight, ClearPastAMountainBesideTheLine) {
  EXPECT_TRUE(Link(Pair({{TerrainKind::kMountain, Box{{4.5, 5.2}, {5.5, 7}}}})));
}

TEST(LineOfSight, WaterAndRobotsDoNotBlock) {
  EXPECT_TRUE(Link(Pair({{TerrainKind::kWater, Box{{4.5, 0}, {5.5, 10}}}})));
  EXPECT_TRUE(Link(Pair({}, {{5, 5}})));  // a third robot in between
}

TEST(LineOfSight, ConcaveMountainBlocksWithItsArmsNotItsNotch) {
  // A U opening upward, arms x in [3, 4] and [6, 7] rising to y = 6: the
  // line y = 5 crosses both arms.
  const Polygon u{{{3, 2}, {7, 2}, {7, 6}, {6, 6}, {6, 3}, {4, 3}, {4, 6}, {3, 6}}};
  EXPECT_FALSE(Link(Pair({{TerrainKind::kMountain, u}})));
  // Lowered below the line: the line runs clear over the U.
  Polygon low = u;
  for (Vec2& v : low.vertices) v.y -= 1.5;
  EXPECT_TRUE(Link(Pair({{TerrainKind::kMountain, low}})));
  // Robots inside the notch see each other past neither arm.
  PhysicsSpec spec = Pair({{TerrainKind::kMountain, u}});
  spec.robots[0].start = {4.5, 4.5};
  spec.robots[1].start = {5.5, 5.5};
  EXPECT_TRUE(Link(spec));
}

TEST(LineOfSight, OutOfRangeIsDown) {
  EXPECT_FALSE(Link(Pair({}), 5.9));
  EXPECT_TRUE(Link(Pair({}), 6.0 + 1e-6));
}

TEST(LineOfSight, FollowsTheRobotsAsTheyMove) {
  PhysicsSpec spec = Pair({{TerrainKind::kMountain, Box{{4.5, 4}, {5.5, 6}}}});
  PhysicsWorld world(spec);
  std::unique_ptr<CommChannel> channel = std::make_unique<LineOfSightChannel>();
  EXPECT_FALSE(channel->LinkUp(0, world, RobotId{0}, RobotId{1}));
  // Both robots move up 2 m: the line y = 7 clears the mountain.
  for (int step = 0; step < 120; ++step) {
    world.SetVelocity(RobotId{0}, {0, 1});
    world.SetVelocity(RobotId{1}, {0, 1});
    world.Step();
  }
  EXPECT_TRUE(channel->LinkUp(1, world, RobotId{0}, RobotId{1}));
  EXPECT_TRUE(channel->LinkUp(1, world, RobotId{1}, RobotId{0}));
}

TEST(LineOfSight, NegativeRangeThrows) {
  EXPECT_THROW(LineOfSightChannel({.range = -1}), std::invalid_argument);
  EXPECT_THROW(LineOfSightChannel({.range = NAN}), std::invalid_argument);
}

}  // namespace
}  // namespace hush
