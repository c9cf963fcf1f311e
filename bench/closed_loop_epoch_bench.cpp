// Seconds per decision epoch of the physics closed loop in C++, the figure
// bench/python_bench.py sets hush.ParallelEnv.step beside: episodes
// 0..EPISODES-1 of WORLD, one after another on one thread
// (ClosedLoop::RunEpisode), under the uniform joint policy (every robot a
// random grid action per epoch, as the Python side's random actions),
// without communication, no recording. Prints the epochs, the seconds and
// the microseconds per epoch.
//
//   ./build/bench/closed_loop_epoch_bench WORLD [EPISODES]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "abstraction/physics_slip.h"
#include "abstraction/world_settings.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: closed_loop_epoch_bench WORLD [EPISODES]\n");
    return 2;
  }
  const long long episodes = argc == 3 ? std::atoll(argv[2]) : 200;
  const hush::WorldSpec world = hush::LoadWorld(argv[1]);
  const hush::GridAbstraction p = hush::BuildGridAbstraction(world);
  const hush::Policy uniform = hush::UniformPolicy(p.game, p.analysis.transient);
  const hush::ClosedLoop loop(p.physics.physics, p.cells, p.map, p.game, p.analysis, uniform,
                              hush::PhysicsGridSlip(p.physics));
  const hush::ClosedLoopOptions options{.max_epochs = world.evaluation.max_steps,
                                        .epoch_duration = p.physics.epoch,
                                        .seed = world.evaluation.seed};
  long long epochs = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long long e = 0; e < episodes; ++e) {
    epochs += loop.RunEpisode(hush::LinkModel::Never(), options, e).epochs;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%lld episodes, %lld epochs, %.3f s, %.2f us per epoch\n", episodes, epochs, seconds,
              1e6 * seconds / static_cast<double>(epochs));
  return 0;
}
