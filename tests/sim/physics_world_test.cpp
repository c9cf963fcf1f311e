#include "sim/physics_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hush {
namespace {

constexpr double kRadius = 0.25;  // m
constexpr double kSlop = 0.005;   // m, Box2D's linear slop: the penetration it tolerates

RobotSpec Robot(const std::string& name, Vec2 start) {
  RobotSpec robot;
  robot.name = name;
  robot.radius = kRadius;
  robot.start = start;
  robot.limits = {.max_speed = 2.0, .max_acceleration = 4.0};
  return robot;
}

PhysicsSpec OpenWorld() {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  return spec;
}

// Drives every robot at a constant velocity for `seconds`, calling `each_step` after each step.
template <typename F>
void Drive(PhysicsWorld& world, const std::vector<Vec2>& velocities, double seconds, F each_step) {
  const int steps = static_cast<int>(std::lround(seconds * world.spec().rate));
  for (int step = 0; step < steps; ++step) {
    for (int i = 0; i < world.robot_count(); ++i) world.SetVelocity(RobotId{i}, velocities[i]);
    world.Step();
    each_step();
  }
}

std::vector<PhysicsEvent> EventsOf(const PhysicsWorld& world, EventKind kind) {
  std::vector<PhysicsEvent> out;
  for (const PhysicsEvent& event : world.events()) {
    if (event.kind == kind) out.push_back(event);
  }
  return out;
}

TEST(PhysicsWorld, RobotsStartWhereSpecifiedAndAreFoundByName) {
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {2, 3}), Robot("b", {7, 8})};
  const PhysicsWorld world(spec);
  EXPECT_EQ(world.robot_count(), 2);
  EXPECT_EQ(world.FindRobot("b"), RobotId{1});
  EXPECT_EQ(world.FindRobot("c"), std::nullopt);
  EXPECT_NEAR(world.Position(RobotId{1}).x, 7.0, 1e-6);
  EXPECT_NEAR(world.Position(RobotId{1}).y, 8.0, 1e-6);
  EXPECT_EQ(world.step_count(), 0);
}

TEST(PhysicsWorld, FreeRobotMovesAtItsVelocity) {
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {2, 3})};
  PhysicsWorld world(spec);
  Drive(world, {{1.0, 0.5}}, 2.0, [] {});
  EXPECT_EQ(world.step_count(), 120);
  EXPECT_NEAR(world.time(), 2.0, 1e-12);
  EXPECT_NEAR(world.Position(RobotId{0}).x, 4.0, 1e-4);
  EXPECT_NEAR(world.Position(RobotId{0}).y, 4.0, 1e-4);
  EXPECT_TRUE(world.events().empty());
}

TEST(PhysicsWorld, WallsOnTheBoundsKeepRobotsIn) {
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {9, 5})};
  PhysicsWorld world(spec);
  double max_x = 0.0;
  Drive(world, {{2.0, 0.0}}, 3.0, [&] { max_x = std::max(max_x, world.Position(RobotId{0}).x); });
  EXPECT_LE(max_x, 10.0 - kRadius + kSlop);
  EXPECT_GE(world.Position(RobotId{0}).x, 10.0 - kRadius - 0.02);
}

TEST(PhysicsWorld, RobotStopsAtAMountainAndDoesNotPass) {
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kMountain, Box{{4, 3}, {6, 7}}}};
  spec.robots = {Robot("a", {2, 5})};
  PhysicsWorld world(spec);
  double max_x = 0.0;
  // At 2 m/s for 4 s it would be 6 m beyond the mountain's face without it.
  Drive(world, {{2.0, 0.0}}, 4.0, [&] { max_x = std::max(max_x, world.Position(RobotId{0}).x); });
  EXPECT_LE(max_x, 4.0 - kRadius + kSlop);
  const Vec2 end = world.Position(RobotId{0});
  EXPECT_GE(end.x, 4.0 - kRadius - 0.02);  // it did reach the face
  EXPECT_NEAR(end.y, 5.0, 1e-4);
  EXPECT_LT(std::abs(world.Velocity(RobotId{0}).x), 0.05);
}

TEST(PhysicsWorld, ConcaveMountainIsSolidEverywhere) {
  // A star mountain: robots driven at it from eight directions stay outside.
  Polygon star;
  for (int k = 0; k < 10; ++k) {
    const double angle = 3.14159265358979 * k / 5, r = k % 2 == 0 ? 2.0 : 0.9;
    star.vertices.push_back({5 + r * std::cos(angle), 5 + r * std::sin(angle)});
  }
  for (int direction = 0; direction < 8; ++direction) {
    const double angle = 2.0 * 3.14159265358979 * (direction + 0.5) / 8;
    const Vec2 toward{-std::cos(angle), -std::sin(angle)};
    PhysicsSpec spec = OpenWorld();
    spec.terrain = {{TerrainKind::kMountain, star}};
    spec.robots = {Robot("a", {5 - 3.5 * toward.x, 5 - 3.5 * toward.y})};
    PhysicsWorld world(spec);
    double closest = INFINITY;
    Drive(world, {2.0 * toward}, 4.0, [&] {
      const Vec2 c = world.Position(RobotId{0});
      EXPECT_FALSE(Contains(star, c)) << "direction " << direction;
      closest = std::min(closest, BoundaryDistance(star, c));
    });
    EXPECT_GE(closest, kRadius - kSlop) << "direction " << direction;
    EXPECT_LE(closest, kRadius + 0.05) << "direction " << direction;  // it got there
  }
}

TEST(PhysicsWorld, WaterEntryIsReportedWhenTheCentreEnters) {
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kMountain, Box{{0, 8}, {1, 9}}},
                  {TerrainKind::kWater, Box{{5, 0}, {7, 10}}}};
  spec.robots = {Robot("a", {2, 5})};
  PhysicsWorld world(spec);
  // At 1 m/s the centre crosses x = 5 at t = 3 s; water does not stop it.
  Drive(world, {{1.0, 0.0}}, 4.0, [] {});
  const std::vector<PhysicsEvent> water = EventsOf(world, EventKind::kWaterEntry);
  ASSERT_EQ(water.size(), 1u);
  EXPECT_EQ(world.events().size(), 1u);
  const double dt = world.step_duration();
  EXPECT_GE(water[0].time, 3.0 - 1e-9);
  EXPECT_LE(water[0].time, 3.0 + dt + 1e-9);
  EXPECT_GE(water[0].position.x, 5.0);
  EXPECT_LE(water[0].position.x, 5.0 + 1.0 * dt + 1e-4);
  EXPECT_EQ(water[0].robot, RobotId{0});
  EXPECT_EQ(water[0].terrain, 1);
  EXPECT_NEAR(world.Position(RobotId{0}).x, 6.0, 1e-4);
}

TEST(PhysicsWorld, DiscOverlappingWaterWithTheCentreOutsideIsNoEntry) {
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kWater, Circle{{5, 5}, 1.0}}};
  // Passing with the centre 0.1 m outside the circle: the disc overlaps 0.15 m.
  spec.robots = {Robot("a", {2, 6.1})};
  PhysicsWorld world(spec);
  Drive(world, {{1.0, 0.0}}, 6.0, [] {});
  EXPECT_TRUE(world.events().empty());
}

TEST(PhysicsWorld, ConcaveWaterNotchIsDry) {
  // A U of water; the robot drives down the dry notch and then into an arm.
  const Polygon u{{{3, 2}, {7, 2}, {7, 6}, {6, 6}, {6, 3}, {4, 3}, {4, 6}, {3, 6}}};
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kWater, u}};
  spec.robots = {Robot("a", {5, 8})};
  PhysicsWorld world(spec);
  // Down to y = 4 (notch floor at 3): still dry.
  Drive(world, {{0.0, -1.0}}, 4.0, [] {});
  EXPECT_TRUE(world.events().empty());
  // Then left into the arm at x = 4: the centre enters after 1 s.
  Drive(world, {{-1.0, 0.0}}, 1.5, [] {});
  ASSERT_EQ(world.events().size(), 1u);
  EXPECT_EQ(world.events()[0].kind, EventKind::kWaterEntry);
  EXPECT_NEAR(world.events()[0].time, 5.0, 1.5 * world.step_duration());
}

TEST(PhysicsWorld, HeadOnRobotsRegisterAContact) {
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {2, 5}), Robot("b", {8, 5})};
  PhysicsWorld world(spec);
  Drive(world, {{1.0, 0.0}, {-1.0, 0.0}}, 4.0, [] {});
  const std::vector<PhysicsEvent> contacts = EventsOf(world, EventKind::kRobotContact);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].robot, RobotId{0});
  EXPECT_EQ(contacts[0].other, RobotId{1});
  // Centres 0.5 m apart at t = 2.75 s; the event state is the first touching one.
  const double dt = world.step_duration();
  EXPECT_GE(contacts[0].time, 2.75 - 1e-9);
  EXPECT_LE(contacts[0].time, 2.75 + dt + 1e-9);
  EXPECT_LE(Distance(contacts[0].position, contacts[0].other_position), 2 * kRadius + 1e-4);
  EXPECT_GE(Distance(contacts[0].position, contacts[0].other_position), 2 * kRadius - 2 * dt);
  // min_separation is 0: no separation events.
  EXPECT_TRUE(EventsOf(world, EventKind::kSeparation).empty());
}

TEST(PhysicsWorld, HeadOnWithMinSeparationGivesBothEventsSeparationFirst) {
  PhysicsSpec spec = OpenWorld();
  spec.min_separation = 0.1;
  spec.robots = {Robot("a", {2, 5}), Robot("b", {8, 5})};
  PhysicsWorld world(spec);
  Drive(world, {{1.0, 0.0}, {-1.0, 0.0}}, 4.0, [] {});
  ASSERT_EQ(world.events().size(), 2u);
  EXPECT_EQ(world.events()[0].kind, EventKind::kSeparation);
  EXPECT_EQ(world.events()[1].kind, EventKind::kRobotContact);
  // Gap 6 - 2t - 0.5 < 0.1 from t = 2.7 s.
  EXPECT_NEAR(world.events()[0].time, 2.7, world.step_duration() + 1e-9);
}

TEST(PhysicsWorld, ClosePassIsASeparationViolationNotAContact) {
  // Lanes 0.55 m apart: the surface gap at the closest point is 0.05 m.
  PhysicsSpec spec = OpenWorld();
  spec.min_separation = 0.1;
  spec.robots = {Robot("a", {2, 5}), Robot("b", {8, 5.55})};
  PhysicsWorld world(spec);
  double min_gap = INFINITY;
  Drive(world, {{1.0, 0.0}, {-1.0, 0.0}}, 6.0, [&] {
    min_gap = std::min(
        min_gap, Distance(world.Position(RobotId{0}), world.Position(RobotId{1})) - 2 * kRadius);
  });
  EXPECT_NEAR(min_gap, 0.05, 0.02);
  ASSERT_EQ(world.events().size(), 1u);
  const PhysicsEvent& event = world.events()[0];
  EXPECT_EQ(event.kind, EventKind::kSeparation);
  // sqrt(dx^2 + 0.55^2) < 0.6 once dx = 6 - 2t < sqrt(0.0575).
  const double t = (6.0 - std::sqrt(0.6 * 0.6 - 0.55 * 0.55)) / 2.0;
  EXPECT_GE(event.time, t - 1e-6);
  EXPECT_LE(event.time, t + world.step_duration());
  EXPECT_LT(Distance(event.position, event.other_position) - 2 * kRadius, 0.1);
  // The lanes did not bend: no contact pushed them apart.
  EXPECT_NEAR(world.Position(RobotId{1}).y, 5.55, 1e-5);
}

TEST(PhysicsWorld, ClosestGapIsTheSmallestGapAfterAnyStep) {
  // The close pass again, with min_separation off: the gap is tracked anyway.
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {2, 5}), Robot("b", {8, 5.55}), Robot("c", {5, 9})};
  PhysicsWorld world(spec);
  EXPECT_NEAR(world.ClosestGap(), Distance({5, 9}, {8, 5.55}) - 2 * kRadius, 1e-12);
  double min_gap = INFINITY;
  Drive(world, {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 0.0}}, 6.0, [&] {
    min_gap = std::min(
        min_gap, Distance(world.Position(RobotId{0}), world.Position(RobotId{1})) - 2 * kRadius);
  });
  EXPECT_NEAR(world.ClosestGap(), min_gap, 1e-6);
  EXPECT_NEAR(world.ClosestGap(), 0.05, 0.02);
  EXPECT_EQ(PhysicsWorld(OpenWorld()).ClosestGap(), INFINITY);
}

TEST(PhysicsWorld, PassWiderThanMinSeparationIsNoEvent) {
  PhysicsSpec spec = OpenWorld();
  spec.min_separation = 0.04;
  spec.robots = {Robot("a", {2, 5}), Robot("b", {8, 5.55})};
  PhysicsWorld world(spec);
  Drive(world, {{1.0, 0.0}, {-1.0, 0.0}}, 6.0, [] {});
  EXPECT_TRUE(world.events().empty());
}

TEST(PhysicsWorld, SeparationRearmsAfterTheGapReopens) {
  PhysicsSpec spec = OpenWorld();
  spec.min_separation = 0.1;
  spec.robots = {Robot("a", {5, 5}), Robot("b", {5.9, 5})};  // gap 0.4
  PhysicsWorld world(spec);
  for (int pass = 0; pass < 2; ++pass) {
    Drive(world, {{0.0, 0.0}, {-0.5, 0.0}}, 1.4, [] {});  // closes the gap, touches, pushes
    Drive(world, {{0.0, 0.0}, {0.5, 0.0}}, 1.0, [] {});   // backs out to a 0.5 m gap
  }
  EXPECT_EQ(EventsOf(world, EventKind::kSeparation).size(), 2u);
  EXPECT_EQ(EventsOf(world, EventKind::kRobotContact).size(), 2u);
}

TEST(PhysicsWorld, RayCastSeesOnlyMountains) {
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kMountain, Box{{4, 4}, {6, 6}}},
                  {TerrainKind::kWater, Box{{4, 7}, {6, 9}}}};
  const PhysicsWorld world(spec);
  EXPECT_TRUE(world.MountainBetween({1, 5}, {9, 5}));
  EXPECT_FALSE(world.MountainBetween({1, 8}, {9, 8}));    // through water
  EXPECT_FALSE(world.MountainBetween({1, 3}, {9, 3}));    // below the mountain
  EXPECT_FALSE(world.MountainBetween({1, 5}, {3.9, 5}));  // stops short
  EXPECT_FALSE(world.MountainBetween({1, 5}, {1, 5}));    // empty segment
}

TEST(PhysicsWorld, InvalidSpecsThrowWithTheReason) {
  auto message = [](const PhysicsSpec& spec) -> std::string {
    try {
      PhysicsWorld world(spec);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "no error";
  };
  auto with = [](auto change) {
    PhysicsSpec spec = OpenWorld();
    spec.robots = {Robot("a", {2, 2}), Robot("b", {5, 5})};
    change(spec);
    return spec;
  };
  auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  EXPECT_EQ(message(with([](PhysicsSpec&) {})), "no error");
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.bounds.max.x = 0; })), "bounds"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.rate = 0; })), "rate"));
  EXPECT_TRUE(
      contains(message(with([](PhysicsSpec& s) { s.velocity_iterations = 0; })), "iterations"));
  EXPECT_TRUE(
      contains(message(with([](PhysicsSpec& s) { s.min_separation = -1; })), "min_separation"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.disturbances.slip_probability = 2; })),
                       "slip_probability"));
  EXPECT_TRUE(
      contains(message(with([](PhysicsSpec& s) {
                 s.terrain = {{TerrainKind::kWater, Polygon{{{0, 0}, {3, 0}, {0, 1}, {1, 1}}}}};
               })),
               "terrain 0: self-intersecting"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.robots[1].radius = 0; })),
                       "robot 1 ('b'): radius"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.robots[1].density = -1; })), "density"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.robots[0].limits.max_speed = NAN; })),
                       "max_speed"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.robots[0].limits.max_speed = 20; })),
                       "max_speed / rate"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.robots[0].start = {0.1, 5};
                       })),
                       "inside the bounds"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.terrain = {{TerrainKind::kMountain, Circle{{2, 2.4}, 0.2}}};
                       })),
                       "robot 0 ('a') starts inside terrain 0"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.terrain = {{TerrainKind::kWater, Box{{1, 1}, {3, 3}}}};
                       })),
                       "starts inside terrain 0"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.robots[1].start = {2.3, 2};
                       })),
                       "starts overlapping robot 0"));
  EXPECT_TRUE(
      contains(message(with([](PhysicsSpec& s) { s.robots[1].name = "a"; })), "duplicate name"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) { s.bounds.max.x = 1e9; })), "100 km"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.terrain = {{TerrainKind::kMountain, Circle{{2e5, 0}, 1}}};
                       })),
                       "terrain 0: coordinates"));
  EXPECT_TRUE(contains(message(with([](PhysicsSpec& s) {
                         s.terrain = {{TerrainKind::kWater, Box{{8, 8}, {8.005, 8.005}}}};
                       })),
                       "terrain 0: too small"));
}

TEST(PhysicsWorld, WaterNextToTheStartIsAllowed) {
  // The disc may overlap water at the start as long as its centre is dry.
  PhysicsSpec spec = OpenWorld();
  spec.terrain = {{TerrainKind::kWater, Box{{2.1, 0}, {4, 10}}}};
  spec.robots = {Robot("a", {2, 5})};
  PhysicsWorld world(spec);
  world.Step();
  EXPECT_TRUE(world.events().empty());
}

TEST(PhysicsWorld, MovesKeepTheWorld) {
  PhysicsSpec spec = OpenWorld();
  spec.robots = {Robot("a", {2, 3})};
  PhysicsWorld first(spec);
  first.SetVelocity(RobotId{0}, {1, 0});
  first.Step();
  PhysicsWorld second = std::move(first);
  second.Step();
  EXPECT_NEAR(second.Position(RobotId{0}).x, 2.0 + 2.0 / 60, 1e-5);
}

}  // namespace
}  // namespace hush
