#include "sim/epoch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hush {

std::vector<WaypointController> MakeControllers(const PhysicsSpec& spec, std::uint64_t seed) {
  std::vector<WaypointController> controllers;
  for (std::size_t i = 0; i < spec.robots.size(); ++i) {
    controllers.emplace_back(spec.robots[i].limits, spec.disturbances, RandomStream::For(seed, i));
  }
  return controllers;
}

int RunEpoch(PhysicsWorld& world, std::span<WaypointController> controllers,
             const EpochOptions& options, EpisodeRecord* record) {
  if (static_cast<int>(controllers.size()) != world.robot_count()) {
    throw std::invalid_argument("RunEpoch: one controller per robot needed");
  }
  if (!std::isfinite(options.duration) || !(options.duration > 0.0)) {
    throw std::invalid_argument("RunEpoch: duration must be > 0 s");
  }
  const int steps =
      std::max(1, static_cast<int>(std::lround(options.duration * world.spec().rate)));
  const double dt = world.step_duration();
  const int robots = world.robot_count();
  for (int step = 0; step < steps; ++step) {
    // Command every robot from its state, then advance the world together.
    for (int i = 0; i < robots; ++i) {
      const RobotId robot{i};
      world.SetVelocity(robot,
                        controllers[i].Command(world.Position(robot), world.Velocity(robot), dt));
    }
    const std::size_t events_before = world.events().size();
    world.Step();
    if (record != nullptr) RecordStep(world, *record);
    if (options.stop_at_event && world.events().size() > events_before) return step + 1;
  }
  return steps;
}

}  // namespace hush
