// Physics episodes per second and real-time factor of the closed loop, side
// by side with bare Box2D stepping of the same world:
//   (a) bare Box2D: the world built with Box2D's API directly
//       (bench/bare_box2d.h), both robots at a constant 1 m/s along their
//       lanes, reversed at the lane ends; nothing else. It runs as many steps
//       as (b) took;
//   (b) ClosedLoop::RunEpisode on one thread, episode after episode: the
//       greedy baseline on the slip-calibrated grid game, Bernoulli(0.5)
//       link (imaginary play half of the time), slip disturbances, events,
//       no recording; a fresh PhysicsWorld per episode.
// The world (4 x 5 cells of 1 m, 60 Hz, robots of radius 0.25 m):
//   W  W  M  W  W
//   S1 .  .  .  G1
//   G2 .  .  .  S2
//   W  W  M  W  W
// Repetitions alternate (b) and (a); prints medians, and the episodes per
// second of ClosedLoop::Estimate on all threads.
//
//   ./build/bench/closed_loop_bench [EPISODES] [REPETITIONS] [--bare-off]
// (--bare-off skips (a) and the all-threads run. To count instructions, which
// the machine's load does not disturb: valgrind --tool=callgrind
// --toggle-collect='*LoopSteps*' (or '*BareSteps*') closed_loop_bench 300 1.)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "abstraction/cell_classification.h"
#include "abstraction/closed_loop.h"
#include "abstraction/slip_calibration.h"
#include "bench/bare_box2d.h"
#include "planning/baseline.h"
#include "planning/transient_program.h"

namespace hush {
namespace {

constexpr double kRate = 60.0;  // Hz
constexpr int kRows = 4, kCols = 5;

Vec2 At(int row, int col) { return {col + 0.5, kRows - row - 0.5}; }

PhysicsSpec LaneWorld() {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {kCols, kRows}};
  spec.rate = kRate;
  spec.min_separation = 0.1;
  spec.disturbances = {.slip_probability = 0.1, .slip_distance = 1.0, .slip_directions = 4};
  for (double y : {0.0, 3.0}) {
    spec.terrain.push_back({TerrainKind::kWater, Box{{0, y}, {2, y + 1}}});
    spec.terrain.push_back({TerrainKind::kMountain, Box{{2, y}, {3, y + 1}}});
    spec.terrain.push_back({TerrainKind::kWater, Box{{3, y}, {5, y + 1}}});
  }
  RobotSpec a, b;
  a.name = "a";
  a.start = At(1, 0);
  b.name = "b";
  b.start = At(2, 4);
  spec.robots = {a, b};
  return spec;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// (a): steps per second of the bare world.
[[gnu::noinline]] double BareSteps(const PhysicsSpec& spec, long long steps) {
  BareBox2dWorld world(spec);
  const long long lane_steps = std::lround((kCols - 1) * kRate);  // 4 m at 1 m/s
  const auto start = std::chrono::steady_clock::now();
  for (long long step = 0; step < steps; ++step) {
    const double direction = (step / lane_steps) % 2 == 0 ? 1.0 : -1.0;
    world.SetVelocity(0, {direction, 0.0});
    world.SetVelocity(1, {-direction, 0.0});
    world.Step();
  }
  return static_cast<double>(steps) / Seconds(start);
}

struct LoopFigures {
  double steps_per_second = 0.0;
  double episodes_per_second = 0.0;
  long long steps = 0;
  long long successes = 0;
};

// (b): episodes 0..episodes-1 on this thread.
[[gnu::noinline]] LoopFigures LoopSteps(const ClosedLoop& loop, const ClosedLoopOptions& options,
                                        long long episodes) {
  LoopFigures figures;
  double simulated = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long long e = 0; e < episodes; ++e) {
    const ClosedLoopEpisode episode =
        loop.RunEpisode(LinkModel::Bernoulli(0.5), options, static_cast<std::uint64_t>(e));
    simulated += episode.time;
    figures.successes += episode.outcome == ClosedLoopOutcome::kSuccess ? 1 : 0;
  }
  const double seconds = Seconds(start);
  figures.steps = std::lround(simulated * kRate);
  figures.steps_per_second = static_cast<double>(figures.steps) / seconds;
  figures.episodes_per_second = static_cast<double>(episodes) / seconds;
  return figures;
}

int Main(int argc, char** argv) {
  const long long episodes = argc > 1 ? std::atoll(argv[1]) : 2000;
  const int repetitions = argc > 2 ? std::atoi(argv[2]) : 7;
  const bool bare_off = argc > 3 && std::string(argv[3]) == "--bare-off";
  if (episodes < 1 || repetitions < 1 || (argc > 3 && !bare_off) || argc > 4) {
    std::fprintf(stderr,
                 "usage: closed_loop_bench [EPISODES >= 1] [REPETITIONS >= 1] [--bare-off]\n");
    return 2;
  }
  // The calibrated game and its greedy baseline (not timed in the loop).
  const PhysicsSpec spec = LaneWorld();
  const CellGrid grid{spec.bounds, kRows, kCols};
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  const auto calibration_start = std::chrono::steady_clock::now();
  const SlipCalibration calibration = CalibrateSlip(spec, 0, grid, map, {.trials = 100});
  const double calibration_seconds = Seconds(calibration_start);
  const std::vector<GridAgent> agents =
      AgentCells(grid, map, spec.robots, {Circle{At(1, 4), 0.3}, Circle{At(2, 0), 0.3}});
  const MarkovGame game =
      MakeGridGame(map, agents, {calibration.mdp, calibration.mdp}, PhysicalCollisions(grid, spec));
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  const TransientTables tables = BuildTransientTables(game, analysis);
  const Policy policy =
      GreedyBaseline(game, analysis, tables, SolveMaxReachAvoid(game, analysis, tables));
  const ClosedLoop loop(spec, grid, map, game, analysis, policy, 0.0);
  const ClosedLoopOptions options{.threads = 1};

  std::vector<double> bare, looped, looped_episodes;
  LoopFigures last;
  for (int r = 0; r < repetitions; ++r) {
    last = LoopSteps(loop, options, episodes);
    looped.push_back(last.steps_per_second);
    looped_episodes.push_back(last.episodes_per_second);
    bare.push_back(bare_off ? NAN : BareSteps(spec, last.steps));
    std::printf("repetition %d: (a) %.0f steps/s  (b) %.0f steps/s, %.0f episodes/s\n", r,
                bare.back(), looped.back(), looped_episodes.back());
  }
  const double a = Median(bare), b = Median(looped);
  std::printf(
      "world: 2 robots, 4 x 5 cells, %.0f Hz, epoch %.3f s; calibration (K = 100): %.2f s\n", kRate,
      DecisionEpoch(grid, spec), calibration_seconds);
  std::printf("%lld episodes x %d repetitions, %lld steps each, success %.3f\n", episodes,
              repetitions, last.steps, static_cast<double>(last.successes) / episodes);
  std::printf("(a) bare Box2D      : median %.0f steps/s, real-time factor %.0f\n", a, a / kRate);
  std::printf("(b) closed loop     : median %.0f steps/s, real-time factor %.0f, %.0f episodes/s\n",
              b, b / kRate, Median(looped_episodes));
  std::printf("(b) / (a) = %.3f (target >= 0.75)\n", b / a);
  if (!bare_off) {
    const auto start = std::chrono::steady_clock::now();
    ClosedLoopOptions all = options;
    all.threads = 0;
    all.episodes = episodes;
    loop.Estimate(LinkModel::Bernoulli(0.5), all);
    std::printf("Estimate on all threads: %.0f episodes/s\n", episodes / Seconds(start));
  }
  return 0;
}

}  // namespace
}  // namespace hush

int main(int argc, char** argv) { return hush::Main(argc, argv); }
