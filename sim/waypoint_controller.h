// WaypointController: drives one robot to a target point within a decision
// epoch, under its speed and acceleration limits, with optional random
// disturbances. Pure kinematics: it maps the robot's position and velocity to
// the velocity to command for the next physics step; RunEpoch (sim/epoch.h)
// feeds it from the PhysicsWorld and applies the command.
//
// Control law (velocity control; the command is applied with
// SetLinearVelocity, so collisions still stop the robot and the next command
// starts from the velocity Box2D actually left it with). With u = a_max dt:
//   e = target - position, d = |e|,
//   desired = min(v_max, V(d)) * e / d,
//   command = velocity + clamp(desired - velocity, |.| <= u).
// V(d) is the discrete braking speed: the largest speed from which braking
// by at most u per step stops exactly at the target, i.e. the V with
//   d / dt = (k + 1) V - u k (k + 1) / 2,   k u < V <= (k + 1) u
// (k full braking steps, then a last step of at most u that lands on the
// target). Following it, the robot stops on the target without overshoot.
//
// Minimum epoch for a move of d metres from rest to rest (continuous-time
// trapezoid or triangle, plus three physics steps for the discrete ramps):
//   T_min(d) = d / v_max + v_max / a_max   if d >= v_max^2 / a_max,
//              2 sqrt(d / a_max)           otherwise,
//   plus 3 dt.
// With disturbances off, any epoch of at least T_min(d) (RunEpoch rounds it
// to the nearest whole step) brings the robot to rest within 1 mm of a
// target d away in free space. The discrete ramps cost at most 2 steps
// over a sweep of v_max 0.3..2.5 m/s, a_max 0.3..1000 m/s^2, d 0.01..6 m and
// 30..240 Hz; the tests cover 1 m moves in the four axis directions and holding.
#pragma once

#include "base/random.h"
#include "sim/geometry.h"

namespace hush {

struct MotionLimits {
  double max_speed = 1.0;         // m/s, v_max
  double max_acceleration = 2.0;  // m/s^2, a_max (also the braking limit)
};

// Random disturbances, all off by default. Each robot draws them from its
// own RandomStream, so an episode is repeatable bit for bit for a seed.
// Noise and pushes act after the limits, so they may exceed v_max and a_max;
// keep a step's travel below the robot's radius (PhysicsWorld's water test
// relies on it for the limits alone).
struct DisturbanceOptions {
  double velocity_noise = 0.0;    // m/s, std dev of Gaussian noise added to each axis of
                                  // the command, drawn every physics step
  double slip_probability = 0.0;  // per epoch: probability that the epoch's target is
                                  // displaced ("slip"), so the robot ends up elsewhere
  double slip_distance = 0.0;     // m, length of that displacement
  int slip_directions = 0;        // 0: uniform random angle; k > 0: one of the k angles
                                  // 2 pi j / k (4: the axis directions)
  double push_probability = 0.0;  // per physics step: probability of a push (an impulse)
  double push_speed = 0.0;        // m/s, velocity change of a push, in a uniform direction
};

// Throws std::invalid_argument naming the field when limits are not finite and
// positive, or disturbances are negative, non-finite or probabilities outside [0, 1].
void CheckMotionLimits(const MotionLimits& limits);
void CheckDisturbances(const DisturbanceOptions& disturbances);

// The distance (m) that braking from `speed` (m/s) by a dt per step covers
// until rest, and its inverse V(d) of the control law (m/s); a in m/s^2.
double BrakingDistance(double speed, double a, double dt);
double BrakingSpeed(double distance, double a, double dt);

class WaypointController {
 public:
  // Throws std::invalid_argument on invalid limits or disturbances (see above).
  WaypointController(const MotionLimits& limits, const DisturbanceOptions& disturbances,
                     RandomStream stream);

  // Starts an epoch heading for `target` (m); to hold a robot, pass its own
  // point. With probability slip_probability the target is displaced by
  // slip_distance for this epoch.
  void SetTarget(Vec2 target);
  Vec2 target() const { return target_; }  // after any slip
  // Starts an epoch holding `velocity` (m/s; its length clipped to
  // max_speed) instead of heading for a target: the commands approach it
  // under the acceleration limit, with the disturbances' noise and pushes
  // (no slip, which displaces targets). The next SetTarget ends it.
  void HoldVelocity(Vec2 velocity);
  bool holding_velocity() const { return holding_; }
  bool slipped() const { return slipped_; }

  // The velocity (m/s) to command for the next physics step of dt seconds,
  // given the robot's current position (m) and velocity (m/s).
  Vec2 Command(Vec2 position, Vec2 velocity, double dt);

  // T_min(d) of the header comment (s), for physics steps of dt seconds.
  static double MinimumEpoch(double distance, const MotionLimits& limits, double dt);

  const MotionLimits& limits() const { return limits_; }
  const RandomStream& stream() const { return stream_; }

 private:
  Vec2 RandomDirection(int directions);

  MotionLimits limits_;
  DisturbanceOptions disturbances_;
  RandomStream stream_;
  Vec2 target_;
  bool slipped_ = false;
  bool holding_ = false;  // HoldVelocity until the next SetTarget
  Vec2 held_;             // m/s, the velocity held
};

}  // namespace hush
