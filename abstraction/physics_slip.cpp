#include "abstraction/physics_slip.h"

#include <span>

namespace hush {

double PhysicsGridSlip(const ContinuousSpec& world) {
  const bool given = !world.abstraction.calibrate.has_value();
  return given && !world.own_slip ? world.abstraction.slip : 0.0;
}

bool PhysicsIsNoiseFree(const ContinuousSpec& world) {
  const DisturbanceOptions& d = world.physics.disturbances;
  const bool displaced = d.slip_probability > 0.0 && d.slip_distance > 0.0;
  const bool pushed = d.push_probability > 0.0 && d.push_speed > 0.0;
  return d.velocity_noise == 0.0 && !displaced && !pushed && PhysicsGridSlip(world) == 0.0;
}

int DrawTargetCell(const LocalMdp& targets, int cell, int action, RandomStream& stream) {
  const std::span<const Successor> row = targets.Successors(cell, action);
  if (row.size() == 1) return row.front().state;
  // Inverse transform over the row; the last successor takes any rounding.
  const double u = stream.Uniform();
  double below = 0.0;
  for (std::size_t k = 0; k + 1 < row.size(); ++k) {
    below += row[k].probability;
    if (u < below) return row[k].state;
  }
  return row.back().state;
}

}  // namespace hush
