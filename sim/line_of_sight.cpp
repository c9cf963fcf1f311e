#include "sim/line_of_sight.h"

#include <cmath>
#include <stdexcept>

namespace hush {

bool InLineOfSight(const PhysicsWorld& world, RobotId a, RobotId b, double range) {
  const Vec2 from = world.Position(a), to = world.Position(b);
  return Distance(from, to) <= range && !world.MountainBetween(from, to);
}

LineOfSightChannel::LineOfSightChannel(const LineOfSightOptions& options) : options_(options) {
  if (!std::isfinite(options.range) || options.range < 0.0) {
    throw std::invalid_argument("LineOfSightChannel: range must be finite and >= 0 m");
  }
}

bool LineOfSightChannel::LinkUp(int /*epoch*/, const PhysicsWorld& world, RobotId a, RobotId b) {
  return InLineOfSight(world, a, b, options_.range);
}

}  // namespace hush
