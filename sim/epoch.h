// RunEpoch: the physics half of one decision epoch. The closed loop sets each
// robot's waypoint (WaypointController::SetTarget), then RunEpoch steps the
// world for the epoch's duration, commanding every robot's velocity from its
// controller before each step, and records the episode when asked.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/episode_record.h"
#include "sim/physics_world.h"
#include "sim/waypoint_controller.h"

namespace hush {

// One controller per robot of the world's spec, with its limits and the
// spec's disturbances; robot i draws from RandomStream::For(seed, i).
std::vector<WaypointController> MakeControllers(const PhysicsSpec& spec, std::uint64_t seed);

struct EpochOptions {
  double duration = 1.0;       // s, rounded to the nearest whole number of physics steps (>= 1)
  bool stop_at_event = false;  // end early after the first step that finds an event
};

// Runs one epoch; `controllers[i]` drives robot i. Appends frames and events
// to `record` when it is not null (RecordStep after every step). Returns the
// number of physics steps taken. Throws std::invalid_argument when the
// controller count differs from the robot count or duration is not positive.
int RunEpoch(PhysicsWorld& world, std::span<WaypointController> controllers,
             const EpochOptions& options, EpisodeRecord* record = nullptr);

}  // namespace hush
