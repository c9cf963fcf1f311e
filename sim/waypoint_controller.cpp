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

double BrakingDistance(double speed, double a, double dt) {
  // m steps of speed, speed - u, ..., the last in (0, u].
  const double u = a * dt, m = std::ceil(speed / u);
  return dt * (m * speed - u * m * (m - 1.0) / 2.0);
}

double BrakingSpeed(double distance, double a, double dt) {
  // Solve u k (k + 1) / 2 <= d / dt < u (k + 1) (k + 2) / 2 for the whole k,
  // guarding the square root's rounding, then the linear piece for V.
  const double u = a * dt, reach = distance / dt;
  double k = std::floor(0.5 * (std::sqrt(1.0 + 8.0 * reach / u) - 1.0));
  k = std::max(k, 0.0);
  while (u * (k + 1.0) * (k + 2.0) / 2.0 <= reach) k += 1.0;
  while (k > 0.0 && u * k * (k + 1.0) / 2.0 > reach) k -= 1.0;
  return (reach + u * k * (k + 1.0) / 2.0) / (k + 1.0);
}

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
  holding_ = false;
  target_ = target;
  slipped_ =
      disturbances_.slip_probability > 0.0 && stream_.Bernoulli(disturbances_.slip_probability);
  if (slipped_) {
    target_ =
        target_ + disturbances_.slip_distance * RandomDirection(disturbances_.slip_directions);
  }
}

void WaypointController::HoldVelocity(Vec2 velocity) {
  holding_ = true;
  slipped_ = false;
  const double speed = Length(velocity);
  held_ = speed > limits_.max_speed ? (limits_.max_speed / speed) * velocity : velocity;
}

Vec2 WaypointController::Command(Vec2 position, Vec2 velocity, double dt) {
  const double a = limits_.max_acceleration;
  const Vec2 error = target_ - position;
  const double distance = Length(error);

  // Cruise at v_max until near its braking distance, then follow V(d). The
  // bound v^2 / (2 a) + (v + a dt) dt >= BrakingDistance(v) spares the
  // exact distance on the common path. Holding a velocity: that one.
  Vec2 desired;
  if (holding_) {
    desired = held_;
  } else if (distance > 0.0) {
    const double v_max = limits_.max_speed;
    const double cruise = 0.5 * v_max * v_max / a + (v_max + a * dt) * dt;
    const double speed =
        distance >= cruise ? v_max : std::min(v_max, BrakingSpeed(distance, a, dt));
    desired = (speed / distance) * error;
  }

  // Acceleration-limited change from the current velocity.
  Vec2 change = desired - velocity;
  const double max_change = a * dt;
  if (Dot(change, change) > max_change * max_change) {
    change = (max_change / Length(change)) * change;
  }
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
