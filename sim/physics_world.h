// PhysicsWorld: the Box2D world of a continuous episode. Robots are dynamic
// discs (no rotation, no gravity, no damping, no friction) inside static walls
// on the world's bounds; mountains are solid static shapes; water shapes are
// sensors, fatal to a robot whose centre enters them. Box2D stays inside the
// .cpp: nothing here exposes its types.
//
// Events (PhysicsEvent), detected during Step():
// - kRobotContact: two robot discs begin to touch (Box2D begin-contact, i.e.
//   centre distance <= sum of radii). Box2D finds the touch at the start of
//   the step after the one that made it; the event carries the time and
//   positions of that first touching state.
// - kSeparation: the surface gap of a pair, |c_a - c_b| - r_a - r_b, falls
//   below min_separation (rising edge: once per approach; re-armed when the
//   gap is back at or above min_separation). Checked after every step, so a
//   close pass that never touches gives this event and no contact; a head-on
//   collision gives both. Off when min_separation is 0.
// - kWaterEntry: a robot's centre enters a water shape (rising edge). The
//   centre is tested only while Box2D reports the disc overlapping the
//   water's sensor; the event carries the time and position after the step
//   that brought the centre in.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/geometry.h"
#include "sim/waypoint_controller.h"

namespace hush {

// A robot of a PhysicsWorld, by value (Box2D 3's b2BodyId model): the index
// of its RobotSpec in PhysicsSpec::robots. Stays valid for the world's life.
struct RobotId {
  int index = -1;
  friend bool operator==(RobotId, RobotId) = default;
};

enum class TerrainKind {
  kMountain,  // solid: robots stop at it; blocks line of sight
  kWater,     // sensor: a robot whose centre enters it is lost
};

struct TerrainSpec {
  TerrainKind kind = TerrainKind::kMountain;
  Shape shape;  // m; concave polygons are split into convex pieces
};

struct RobotSpec {
  std::string name;
  double radius = 0.25;  // m, disc radius
  Vec2 start;            // m, centre at time 0
  MotionLimits limits;   // speed and acceleration limits for its controller
  double density = 1.0;  // kg/m^2; mass = density * pi * radius^2
};

struct PhysicsSpec {
  Box bounds;                        // m; static walls on its boundary keep the robots in
  std::vector<TerrainSpec> terrain;  // mountains and water
  std::vector<RobotSpec> robots;
  double rate = 60.0;               // Hz, fixed physics step dt = 1 / rate
  int velocity_iterations = 8;      // Box2D solver iterations per step
  int position_iterations = 3;      // Box2D position-correction iterations per step
  double min_separation = 0.0;      // m: a surface gap below this is a separation violation
  DisturbanceOptions disturbances;  // for every robot's controller (sim/epoch.h)
};

enum class EventKind { kRobotContact, kSeparation, kWaterEntry };

struct PhysicsEvent {
  EventKind kind = EventKind::kRobotContact;
  double time = 0.0;      // s since the start of the episode
  std::int64_t step = 0;  // physics steps taken when the state of the event held
  RobotId robot;          // the robot (the lower index of a pair)
  RobotId other;          // the other robot of a pair; index -1 for water
  int terrain = -1;       // water: index into PhysicsSpec::terrain; else -1
  Vec2 position;          // m, centre of `robot`
  Vec2 other_position;    // m, centre of `other` (pairs only)
};

class PhysicsWorld {
 public:
  // Builds the Box2D world. Throws std::invalid_argument with what and which
  // item when the spec is invalid: bounds, shapes (see ValidateShape;
  // coordinates beyond 100 km; shapes too small for Box2D, whose convex
  // pieces are welded at 1 cm and dropped below 1 mm^2), robots (radius,
  // density, limits, start outside the bounds or inside a mountain, water or
  // another robot, duplicate names, a step longer than the radius at full
  // speed), rate, iterations, min_separation, disturbances.
  explicit PhysicsWorld(const PhysicsSpec& spec);
  ~PhysicsWorld();
  PhysicsWorld(PhysicsWorld&&) noexcept;
  PhysicsWorld& operator=(PhysicsWorld&&) noexcept;

  const PhysicsSpec& spec() const;
  int robot_count() const;
  std::optional<RobotId> FindRobot(std::string_view name) const;

  Vec2 Position(RobotId robot) const;  // m, centre
  Vec2 Velocity(RobotId robot) const;  // m/s
  // Sets a robot's velocity (m/s); it holds until changed or a collision changes it.
  void SetVelocity(RobotId robot, Vec2 velocity);

  // Advances one fixed step of 1 / rate seconds and detects events.
  void Step();
  std::int64_t step_count() const;
  double step_duration() const;  // s, 1 / rate
  double time() const;           // s, step_count * step_duration

  // Every event so far, in the order found.
  const std::vector<PhysicsEvent>& events() const;

  // The smallest surface gap |c_a - c_b| - r_a - r_b of any robot pair, at
  // the start or after any step so far (m; below 0 while discs overlap,
  // +infinity with fewer than two robots).
  double ClosestGap() const;

  // Whether the segment from a to b meets a mountain (a Box2D ray cast; water,
  // walls and robots do not count). False when a and b coincide.
  bool MountainBetween(Vec2 a, Vec2 b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hush
