#include "sim/episode_record.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "sim/epoch.h"

namespace hush {
namespace {

TEST(PairIndex, NumbersEveryUnorderedPairOnce) {
  for (int n = 2; n <= 6; ++n) {
    std::set<int> seen;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const int k = PairIndex(i, j, n);
        EXPECT_EQ(k, PairIndex(j, i, n));
        EXPECT_GE(k, 0);
        EXPECT_LT(k, PairCount(n));
        seen.insert(k);
      }
    }
    EXPECT_EQ(static_cast<int>(seen.size()), PairCount(n));
  }
  EXPECT_EQ(PairIndex(0, 1, 3), 0);
  EXPECT_EQ(PairIndex(0, 2, 3), 1);
  EXPECT_EQ(PairIndex(1, 2, 3), 2);
}

PhysicsSpec TwoRobotsTowardWater() {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  spec.terrain = {{TerrainKind::kWater, Box{{6, 0}, {8, 3}}}};
  for (Vec2 start : {Vec2{2, 2}, Vec2{2, 6}}) {
    RobotSpec robot;
    robot.name = start.y < 5 ? "low" : "high";
    robot.start = start;
    spec.robots.push_back(robot);
  }
  return spec;
}

TEST(TeamLinkUp, IsUpOnlyWhenEveryPairIs) {
  EXPECT_TRUE(TeamLinkUp(std::vector<std::uint8_t>{}));  // one robot
  EXPECT_TRUE(TeamLinkUp(std::vector<std::uint8_t>{1, 1, 1}));
  EXPECT_FALSE(TeamLinkUp(std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_FALSE(TeamLinkUp(std::vector<std::uint8_t>{0}));
}

TEST(EpisodeRecord, FramesEveryKthStepWithThePoses) {
  const PhysicsSpec spec = TwoRobotsTowardWater();
  PhysicsWorld world(spec);
  EpisodeRecord record = StartRecord(world, 4);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget({7, 2});  // into the water
  controllers[1].SetTarget({7, 6});
  const int steps = RunEpoch(world, controllers, {.duration = 1.0}, &record);
  ASSERT_EQ(steps, 60);
  EXPECT_EQ(record.robot_count, 2);
  EXPECT_DOUBLE_EQ(record.step_duration, 1.0 / 60);
  ASSERT_EQ(record.frame_count, 1 + 60 / 4);
  EXPECT_EQ(record.poses.size(), 2u * 2u * record.frame_count);
  EXPECT_EQ(record.FrameStep(record.frame_count - 1), 60);
  EXPECT_FLOAT_EQ(record.Pose(0, 1).y, 6.0f);
  const Vec2 last = world.Position(RobotId{1});
  EXPECT_FLOAT_EQ(record.Pose(record.frame_count - 1, 1).x, static_cast<float>(last.x));
  EXPECT_TRUE(record.events.empty());

  // A record started mid-episode counts frames from its first step.
  EpisodeRecord later = StartRecord(world, 7);
  EXPECT_EQ(later.first_step, 60);
  RunEpoch(world, controllers, {.duration = 1.0}, &later);
  EXPECT_EQ(later.frame_count, 1 + 60 / 7);
  EXPECT_EQ(later.FrameStep(later.frame_count - 1), 60 + 7 * (60 / 7));
}

TEST(EpisodeRecord, CollectsEveryEventOnce) {
  const PhysicsSpec spec = TwoRobotsTowardWater();
  PhysicsWorld world(spec);
  EpisodeRecord record = StartRecord(world);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget({7, 2});
  controllers[1].SetTarget({7, 6});
  for (int epoch = 0; epoch < 6; ++epoch) {
    record.epochs.push_back(
        {.epoch = epoch,
         .step = world.step_count(),
         .believed = {world.Position(RobotId{0}), {2, 6}, {2, 2}, world.Position(RobotId{1})},
         .links = {1}});
    RunEpoch(world, controllers, {.duration = 1.0}, &record);
  }
  ASSERT_EQ(record.events.size(), 1u);
  EXPECT_EQ(record.events[0].kind, EventKind::kWaterEntry);
  EXPECT_EQ(record.events[0].robot, RobotId{0});
  EXPECT_EQ(record.events.size(), world.events().size());
  EXPECT_EQ(record.epochs.size(), 6u);
  EXPECT_EQ(record.epochs[3].step, 180);
}

TEST(EpisodeRecord, FrameEveryMustBePositive) {
  const PhysicsWorld world(TwoRobotsTowardWater());
  EXPECT_THROW(StartRecord(world, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hush
