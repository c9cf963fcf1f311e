#include "sim/waypoint_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hush {
namespace {

void CheckPositive(double value, const char* name) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be finite and > 0");
  }
}

void CheckNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string(name) + " must be finite and >= 0");
  }
}

void CheckProbability(double value, const char* name) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string(name) + " must be a probability in [0, 1]");
  }
}

}  // namespace

void CheckMotionLimits(const MotionLimits& limits) {
  CheckPositive(limits.max_speed, "max_speed");
  CheckPositive(limits.max_acceleration, "max_acceleration");
}

void CheckDisturbances(const DisturbanceOptions& disturbances) {
  CheckNonNegative(disturbances.velocity_noise, "velocity_noise");
  CheckProbability(disturbances.slip_probability, "slip_probability");
  CheckNonNegative(disturbances.slip_distance, "slip_distance");
  if (disturbances.slip_directions < 0) throw std::invalid_argument("slip_directions must be >= 0");
  CheckProbability(disturbances.push_probability, "push_probability");
  CheckNonNegative(disturbances.push_speed, "push_speed");
}

WaypointController::WaypointController(const MotionLimits& limits,
                                       const DisturbanceOptions& disturbances, RandomStream stream)
    : limits_(limits), disturbances_(disturbances), stream_(stream) {
  CheckMotionLimits(limits);
  CheckDisturbances(disturbances);
}

Vec2 WaypointController::RandomDirection(int directions) {
  const double turns = directions > 0 ? static_cast<double>(stream_.Below(directions)) / directions
                                      : stream_.Uniform();
  const double angle = 2.0 * std::numbers::pi * turns;
  return {std::cos(angle), std::sin(angle)};
}

void WaypointController::SetTarget(Vec2 target) {
  target_ = target;
  slipped_ =
      disturbances_.slip_probability > 0.0 && stream_.Bernoulli(disturbances_.slip_probability);
  if (slipped_) {
    target_ =
        target_ + disturbances_.slip_distance * RandomDirection(disturbances_.slip_directions);
  }
}

Vec2 WaypointController::Command(Vec2 position, Vec2 velocity, double dt) {
  const double a = limits_.max_acceleration;
  const Vec2 error = target_ - position;
  const double distance = Length(error);

  // Speed on the discrete braking curve toward the target.
  Vec2 desired;
  if (distance > 0.0) {
    const double half_step = 0.5 * a * dt;
    const double braking = -half_step + std::sqrt(half_step * half_step + 2.0 * a * distance);
    const double speed = std::min({limits_.max_speed, braking, distance / dt});
    desired = (speed / distance) * error;
  }

  // Acceleration-limited change from the current velocity.
  Vec2 change = desired - velocity;
  const double change_length = Length(change);
  if (change_length > a * dt) change = (a * dt / change_length) * change;
  Vec2 command = velocity + change;

  // Disturbances: command noise, then the occasional push.
  if (disturbances_.velocity_noise > 0.0) {
    const double sigma = disturbances_.velocity_noise;
    command.x += sigma * stream_.Normal();
    command.y += sigma * stream_.Normal();
  }
  if (disturbances_.push_probability > 0.0 && stream_.Bernoulli(disturbances_.push_probability)) {
    command = command + disturbances_.push_speed * RandomDirection(0);
  }
  return command;
}

double WaypointController::MinimumEpoch(double distance, const MotionLimits& limits, double dt) {
  const double v = limits.max_speed, a = limits.max_acceleration;
  const double ramps = distance >= v * v / a ? distance / v + v / a : 2.0 * std::sqrt(distance / a);
  return ramps + 3.0 * dt;
}

}  // namespace hush
