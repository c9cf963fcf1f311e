// Communication between robot pairs in the physics: the availability
// interface every channel model offers the closed loop, and the line-of-sight
// channel (a link is up iff the robots are within range and no mountain lies
// on the segment between their centres; water and robots do not block).
#pragma once

#include "sim/link_model.h"
#include "sim/physics_world.h"

namespace hush {

// Whether a pair of robots can exchange states at a decision epoch. The
// closed loop asks once per pair and epoch, in increasing epoch order, with
// the world as it stands at the start of that epoch; stochastic models may
// keep history (hence non-const).
class CommChannel {
 public:
  virtual ~CommChannel() = default;
  virtual bool LinkUp(int epoch, const PhysicsWorld& world, RobotId a, RobotId b) = 0;
};

struct LineOfSightOptions {
  double range = kDefaultLineOfSightRange;  // m, largest centre distance at which a link can be up
};

// True iff |c_a - c_b| <= range and PhysicsWorld::MountainBetween(c_a, c_b) is false.
bool InLineOfSight(const PhysicsWorld& world, RobotId a, RobotId b, double range);

class LineOfSightChannel final : public CommChannel {
 public:
  // Throws std::invalid_argument when range is negative or not finite.
  explicit LineOfSightChannel(const LineOfSightOptions& options = {});
  bool LinkUp(int epoch, const PhysicsWorld& world, RobotId a, RobotId b) override;

 private:
  LineOfSightOptions options_;
};

}  // namespace hush
