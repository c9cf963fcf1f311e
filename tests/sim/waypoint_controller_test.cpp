#include "sim/waypoint_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>

#include "sim/epoch.h"
#include "sim/physics_world.h"

namespace hush {
namespace {

const Vec2 kStart{5, 5};
const Vec2 kNeighbours[] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};  // right, up, left, down

PhysicsSpec OneRobot(const MotionLimits& limits, double rate = 60.0) {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  spec.rate = rate;
  RobotSpec robot;
  robot.name = "a";
  robot.start = kStart;
  robot.limits = limits;
  spec.robots = {robot};
  return spec;
}

// Where the robot is after one epoch of `duration` s heading for start + offset;
// the epoch is recorded into `record` when given.
Vec2 AfterOneEpoch(const PhysicsSpec& spec, Vec2 offset, double duration,
                   EpisodeRecord* record = nullptr) {
  PhysicsWorld world(spec);
  if (record != nullptr) *record = StartRecord(world);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget(kStart + offset);
  RunEpoch(world, controllers, {.duration = duration}, record);
  return world.Position(RobotId{0});
}

struct LimitCase {
  MotionLimits limits;
  double rate;
  friend void PrintTo(const LimitCase& c, std::ostream* out) {
    *out << "v_max " << c.limits.max_speed << " a_max " << c.limits.max_acceleration << " rate "
         << c.rate;
  }
};

class ReachesNeighbours : public ::testing::TestWithParam<LimitCase> {};

TEST_P(ReachesNeighbours, WithinTheMinimumEpoch) {
  const auto [limits, rate] = GetParam();
  const PhysicsSpec spec = OneRobot(limits, rate);
  const double epoch = WaypointController::MinimumEpoch(1.0, limits, 1.0 / rate);
  for (Vec2 offset : kNeighbours) {
    EpisodeRecord record;
    const Vec2 end = AfterOneEpoch(spec, offset, epoch, &record);
    EXPECT_LT(Distance(end, kStart + offset), 0.001) << "offset " << offset.x << ", " << offset.y;
    // At rest at the end: the last two frames coincide to 1 mm / step.
    const int last = record.frame_count - 1;
    EXPECT_LT(Distance(record.Pose(last, 0), record.Pose(last - 1, 0)), 0.001);
  }
}

TEST_P(ReachesNeighbours, NotMuchSoonerSoTheLimitsHold) {
  // With 80% of the minimum epoch the limits make the move impossible.
  const auto [limits, rate] = GetParam();
  const PhysicsSpec spec = OneRobot(limits, rate);
  const double epoch = WaypointController::MinimumEpoch(1.0, limits, 1.0 / rate);
  for (Vec2 offset : kNeighbours) {
    EXPECT_GT(Distance(AfterOneEpoch(spec, offset, 0.8 * epoch), kStart + offset), 0.02);
  }
}

TEST_P(ReachesNeighbours, SpeedAndAccelerationStayWithinTheLimits) {
  const auto [limits, rate] = GetParam();
  const PhysicsSpec spec = OneRobot(limits, rate);
  PhysicsWorld world(spec);
  EpisodeRecord record = StartRecord(world);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget(kStart + Vec2{3, 1.5});
  RunEpoch(world, controllers, {.duration = 6.0}, &record);
  const double dt = 1.0 / rate;
  Vec2 previous_velocity;
  for (int f = 1; f < record.frame_count; ++f) {
    const Vec2 velocity = (1.0 / dt) * (record.Pose(f, 0) - record.Pose(f - 1, 0));
    EXPECT_LE(Length(velocity), limits.max_speed * (1 + 1e-4) + 1e-4) << "frame " << f;
    EXPECT_LE(Length(velocity - previous_velocity),
              limits.max_acceleration * dt * (1 + 1e-3) + 1e-3)
        << "frame " << f;
    previous_velocity = velocity;
  }
}

INSTANTIATE_TEST_SUITE_P(Limits, ReachesNeighbours,
                         ::testing::Values(LimitCase{{1.0, 2.0}, 60.0},  // trapezoid
                                           LimitCase{{2.0, 1.0}, 60.0},  // triangle
                                           LimitCase{{1.5, 3.0}, 30.0},  // coarse steps
                                           LimitCase{{0.5, 0.5}, 120.0}));

TEST(WaypointController, BrakingSpeedInvertsBrakingDistance) {
  const double a = 2.0, dt = 1.0 / 60, u = a * dt;
  for (double speed = 0.001; speed < 5.0; speed *= 1.05) {
    EXPECT_NEAR(BrakingSpeed(BrakingDistance(speed, a, dt), a, dt), speed, 1e-9 * (1 + speed));
  }
  // Braking from 3 u: steps of 3u, 2u, u.
  EXPECT_NEAR(BrakingDistance(3 * u, a, dt), 6 * u * dt, 1e-15);
  EXPECT_EQ(BrakingSpeed(0.0, a, dt), 0.0);
}

TEST(WaypointController, MinimumEpochSufficesAcrossLimitsAndDistances) {
  // Pure kinematics (x += v dt, as Box2D moves a free disc), epochs rounded to
  // whole steps as RunEpoch does; the robot never overshoots the target.
  for (double rate : {30.0, 60.0, 240.0}) {
    for (double v : {0.3, 1.0, 2.5}) {
      for (double a : {0.3, 2.0, 40.0, 1000.0}) {
        for (double d = 0.01; d < 6.0; d *= 1.1) {
          if (v / rate >= 0.25) continue;
          const double dt = 1.0 / rate;
          WaypointController controller({v, a}, {}, RandomStream(1));
          controller.SetTarget({d, 0});
          const long steps = std::lround(WaypointController::MinimumEpoch(d, {v, a}, dt) * rate);
          Vec2 position, velocity;
          double farthest = 0.0;
          for (long step = 0; step < steps; ++step) {
            velocity = controller.Command(position, velocity, dt);
            position = position + dt * velocity;
            farthest = std::max(farthest, position.x);
          }
          EXPECT_LE(farthest, d + 1e-9) << "overshoot " << v << " " << a << " " << d << " " << rate;
          EXPECT_LT(Distance(position, {d, 0}), 0.001) << v << " " << a << " " << d << " " << rate;
          EXPECT_LT(Length(velocity), 0.001) << v << " " << a << " " << d << " " << rate;
        }
      }
    }
  }
}

TEST(WaypointController, HoldsItsOwnPoint) {
  const PhysicsSpec spec = OneRobot({});
  EXPECT_LT(Distance(AfterOneEpoch(spec, {0, 0}, 1.0), kStart), 1e-6);
}

TEST(WaypointController, HoldBringsADriftingRobotBack) {
  const PhysicsSpec spec = OneRobot({.max_speed = 1.0, .max_acceleration = 2.0});
  PhysicsWorld world(spec);
  world.SetVelocity(RobotId{0}, {0.8, -0.4});
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget(kStart);
  RunEpoch(world, controllers, {.duration = 2.0});
  EXPECT_LT(Distance(world.Position(RobotId{0}), kStart), 0.001);
}

TEST(WaypointController, MountainInTheWayStopsTheMove) {
  PhysicsSpec spec = OneRobot({});
  spec.terrain = {{TerrainKind::kMountain, Box{{5.5, 4}, {6.5, 6}}}};
  PhysicsWorld world(spec);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  controllers[0].SetTarget({7, 5});
  RunEpoch(world, controllers, {.duration = 4.0});
  EXPECT_LE(world.Position(RobotId{0}).x, 5.5 - 0.25 + 0.005);
}

// Runs 20 epochs of a two-robot patrol with every disturbance on.
EpisodeRecord DisturbedEpisode(std::uint64_t seed) {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  spec.min_separation = 0.1;
  spec.disturbances = {.velocity_noise = 0.2,
                       .slip_probability = 0.3,
                       .slip_distance = 1.0,
                       .slip_directions = 4,
                       .push_probability = 0.02,
                       .push_speed = 0.5};
  spec.terrain = {{TerrainKind::kMountain, Box{{4.2, 4.2}, {5.8, 5.8}}}};
  spec.robots.resize(2);
  spec.robots[0].start = {2, 2};
  spec.robots[1].start = {8, 8};
  PhysicsWorld world(spec);
  EpisodeRecord record = StartRecord(world);
  std::vector<WaypointController> controllers = MakeControllers(spec, seed);
  const Vec2 corners[] = {{2, 2}, {8, 2}, {8, 8}, {2, 8}};
  for (int epoch = 0; epoch < 20; ++epoch) {
    controllers[0].SetTarget(corners[(epoch + 1) % 4]);
    controllers[1].SetTarget(corners[(epoch + 3) % 4]);
    RunEpoch(world, controllers, {.duration = 7.0}, &record);
  }
  return record;
}

TEST(WaypointController, DisturbedEpisodesRepeatBitForBitAndDependOnTheSeed) {
  const EpisodeRecord first = DisturbedEpisode(11), again = DisturbedEpisode(11);
  const EpisodeRecord other = DisturbedEpisode(12);
  ASSERT_EQ(first.poses.size(), again.poses.size());
  EXPECT_EQ(first.poses, again.poses);  // float for float
  EXPECT_EQ(first.events.size(), again.events.size());
  ASSERT_EQ(first.poses.size(), other.poses.size());
  EXPECT_NE(first.poses, other.poses);
}

TEST(WaypointController, DisturbancesMoveTheRobotOffItsTarget) {
  PhysicsSpec spec = OneRobot({});
  spec.disturbances = {.velocity_noise = 0.3, .push_probability = 0.05, .push_speed = 1.0};
  PhysicsWorld world(spec);
  std::vector<WaypointController> controllers = MakeControllers(spec, 3);
  controllers[0].SetTarget(kStart + Vec2{1, 0});
  // During the epoch the path leaves the straight line to the target.
  EpisodeRecord record = StartRecord(world);
  RunEpoch(world, controllers, {.duration = 1.0}, &record);
  double max_offset = 0.0;
  for (int f = 0; f < record.frame_count; ++f) {
    max_offset = std::max(max_offset, std::abs(record.Pose(f, 0).y - kStart.y));
  }
  EXPECT_GT(max_offset, 0.01);
}

TEST(WaypointController, SlipFrequencyAndDirections) {
  // Bernoulli(0.25) over n epochs; 4 standard deviations of tolerance.
  const int n = 4000;
  const double p = 0.25;
  WaypointController controller({},
                                {.slip_probability = p, .slip_distance = 1.0, .slip_directions = 4},
                                RandomStream::For(9, 0));
  int slips = 0;
  int per_direction[4] = {};
  for (int epoch = 0; epoch < n; ++epoch) {
    controller.SetTarget({5, 5});
    if (!controller.slipped()) {
      EXPECT_EQ(controller.target(), (Vec2{5, 5}));
      continue;
    }
    ++slips;
    const Vec2 d = controller.target() - Vec2{5, 5};
    EXPECT_NEAR(Length(d), 1.0, 1e-12);
    const int direction =
        static_cast<int>(std::lround(std::atan2(d.y, d.x) / (std::numbers::pi / 2) + 4)) % 4;
    EXPECT_NEAR(std::abs(d.x) + std::abs(d.y), 1.0, 1e-12);  // along an axis
    ++per_direction[direction];
  }
  const double tolerance = 4.0 * std::sqrt(p * (1 - p) / n);
  EXPECT_NEAR(static_cast<double>(slips) / n, p, tolerance);
  for (int count : per_direction) {
    EXPECT_NEAR(static_cast<double>(count) / slips, 0.25, 4.0 * std::sqrt(0.25 * 0.75 / slips));
  }
}

TEST(WaypointController, SlipInThePhysicsEndsTheEpochElsewhere) {
  PhysicsSpec spec = OneRobot({});
  spec.disturbances = {.slip_probability = 1.0, .slip_distance = 1.0, .slip_directions = 4};
  PhysicsWorld world(spec);
  std::vector<WaypointController> controllers = MakeControllers(spec, 5);
  controllers[0].SetTarget(kStart + Vec2{1, 0});
  ASSERT_TRUE(controllers[0].slipped());
  RunEpoch(world, controllers, {.duration = 3.0});
  const Vec2 end = world.Position(RobotId{0});
  EXPECT_LT(Distance(end, controllers[0].target()), 0.001);
  EXPECT_GT(Distance(end, kStart + Vec2{1, 0}), 0.99);
}

TEST(WaypointController, InvalidOptionsThrow) {
  const RandomStream stream(1);
  EXPECT_THROW(WaypointController({.max_speed = 0}, {}, stream), std::invalid_argument);
  EXPECT_THROW(WaypointController({.max_acceleration = -1}, {}, stream), std::invalid_argument);
  EXPECT_THROW(WaypointController({}, {.velocity_noise = -0.1}, stream), std::invalid_argument);
  EXPECT_THROW(WaypointController({}, {.slip_probability = 1.5}, stream), std::invalid_argument);
  EXPECT_THROW(WaypointController({}, {.slip_directions = -1}, stream), std::invalid_argument);
  EXPECT_THROW(WaypointController({}, {.push_probability = NAN}, stream), std::invalid_argument);
}

TEST(RunEpoch, RejectsAMismatchAndStopsAtEvents) {
  PhysicsSpec spec = OneRobot({});
  spec.terrain = {{TerrainKind::kWater, Box{{5.5, 0}, {7, 10}}}};
  PhysicsWorld world(spec);
  std::vector<WaypointController> none;
  EXPECT_THROW(RunEpoch(world, none, {}), std::invalid_argument);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  EXPECT_THROW(RunEpoch(world, controllers, {.duration = 0}), std::invalid_argument);
  controllers[0].SetTarget({6, 5});
  const int steps = RunEpoch(world, controllers, {.duration = 3.0, .stop_at_event = true});
  ASSERT_EQ(world.events().size(), 1u);
  EXPECT_EQ(steps, world.events()[0].step);
  EXPECT_LT(steps, 180);
}

}  // namespace
}  // namespace hush
