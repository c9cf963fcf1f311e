#include "abstraction/world_closed_loop.h"

#include "abstraction/physics_slip.h"
#include "abstraction/world_settings.h"

namespace hush {

ClosedLoop MakeClosedLoop(const GridAbstraction& problem, const Policy& policy) {
  return ClosedLoop(problem.physics.physics, problem.cells, problem.map, problem.game,
                    problem.analysis, policy, PhysicsGridSlip(problem.physics));
}

ClosedLoopOptions ClosedLoopOptionsFromWorld(const WorldSpec& world,
                                             const GridAbstraction& problem) {
  ClosedLoopOptions options;
  options.episodes = 1;
  options.max_epochs = world.evaluation.max_steps;
  options.epoch_duration = problem.physics.epoch;
  options.seed = world.evaluation.seed;
  options.believed_end = ToBelievedEnd(world.evaluation.believed_end);
  return options;
}

}  // namespace hush
