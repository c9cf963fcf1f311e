// Physics steps per second and real-time factor of
//   (a) bare Box2D: a world with two robots and eight rocks, robots given a
//       constant velocity (reversed at the end of their lane), nothing else;
//   (b) the same world through PhysicsWorld, with the waypoint controllers
//       (disturbances off), event detection and an EpisodeRecord frame every step.
// Run side by side, several repetitions each, alternating; prints medians.
//
//   ./build/bench/physics_bench [STEPS] [REPETITIONS] [--only a|b]
// (--only runs one side, e.g. under valgrind --tool=callgrind to count
// instructions, which the machine's load does not disturb.)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bare_box2d.h"
#include "sim/epoch.h"
#include "sim/physics_world.h"

namespace hush {
namespace {

constexpr double kRate = 60.0;          // Hz
constexpr double kSpeed = 1.0;          // m/s
constexpr double kLaneStart = 1.0;      // m
constexpr double kLaneEnd = 9.0;        // m
const double kLaneY[2] = {3.75, 6.25};  // m, one lane per robot, between rock rows

// Eight hexagonal rocks on a 3 x 3 grid without its centre.
std::vector<Polygon> Rocks() {
  std::vector<Polygon> rocks;
  for (int row = 1; row <= 3; ++row) {
    for (int col = 1; col <= 3; ++col) {
      if (row == 2 && col == 2) continue;
      Polygon hexagon;
      for (int k = 0; k < 6; ++k) {
        const double angle = 2.0 * 3.14159265358979 * k / 6;
        hexagon.vertices.push_back(
            {2.5 * col + 0.6 * std::cos(angle), 2.5 * row + 0.6 * std::sin(angle)});
      }
      rocks.push_back(hexagon);
    }
  }
  return rocks;
}

PhysicsSpec BenchSpec() {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {10, 10}};
  spec.rate = kRate;
  spec.min_separation = 0.1;
  for (const Polygon& rock : Rocks()) spec.terrain.push_back({TerrainKind::kMountain, rock});
  for (int i = 0; i < 2; ++i) {
    RobotSpec robot;
    robot.name = std::string(1, static_cast<char>('a' + i));
    robot.start = {i == 0 ? kLaneStart : kLaneEnd, kLaneY[i]};
    robot.limits = {.max_speed = kSpeed, .max_acceleration = 2.0};
    spec.robots.push_back(robot);
  }
  return spec;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// (a): the world built with Box2D's API directly. Returns steps per second.
double BareBox2d(const PhysicsSpec& spec, int steps) {
  BareBox2dWorld world(spec);
  // Constant velocity along each lane, reversed every lane length.
  const int lane_steps = static_cast<int>((kLaneEnd - kLaneStart) / kSpeed * kRate);
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) {
    const double direction = (step / lane_steps) % 2 == 0 ? 1.0 : -1.0;
    world.SetVelocity(0, {direction * kSpeed, 0.0});
    world.SetVelocity(1, {-direction * kSpeed, 0.0});
    world.Step();
  }
  return steps / Seconds(start);
}

// (b): PhysicsWorld, controllers to alternate lane ends, a frame every step.
double ThroughPhysicsWorld(const PhysicsSpec& spec, int steps, std::size_t* events) {
  PhysicsWorld world(spec);
  std::vector<WaypointController> controllers = MakeControllers(spec, 1);
  EpisodeRecord record = StartRecord(world, 1, steps);
  const double epoch =
      WaypointController::MinimumEpoch(kLaneEnd - kLaneStart, spec.robots[0].limits, 1.0 / kRate);
  const auto start = std::chrono::steady_clock::now();
  for (int epoch_index = 0; world.step_count() < steps; ++epoch_index) {
    const bool outward = epoch_index % 2 == 0;
    controllers[0].SetTarget({outward ? kLaneEnd : kLaneStart, kLaneY[0]});
    controllers[1].SetTarget({outward ? kLaneStart : kLaneEnd, kLaneY[1]});
    const double left = (steps - world.step_count()) / kRate;
    RunEpoch(world, controllers, {.duration = std::min(epoch, left)}, &record);
  }
  const double rate = world.step_count() / Seconds(start);
  *events = record.events.size();
  return rate;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int Main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200000;
  const int repetitions = argc > 2 ? std::atoi(argv[2]) : 7;
  const std::string only = argc > 4 && std::string(argv[3]) == "--only" ? argv[4] : "";
  if (steps < 1 || repetitions < 1 || (argc > 3 && only != "a" && only != "b")) {
    std::fprintf(stderr, "usage: physics_bench [STEPS >= 1] [REPETITIONS >= 1] [--only a|b]\n");
    return 2;
  }
  const PhysicsSpec spec = BenchSpec();
  std::vector<double> bare, wrapped;
  std::size_t events = 0;
  for (int r = 0; r < repetitions; ++r) {
    bare.push_back(only == "b" ? NAN : BareBox2d(spec, steps));
    wrapped.push_back(only == "a" ? NAN : ThroughPhysicsWorld(spec, steps, &events));
    std::printf("repetition %d: (a) %.0f steps/s  (b) %.0f steps/s\n", r, bare.back(),
                wrapped.back());
  }
  const double a = Median(bare), b = Median(wrapped);
  std::printf("world: 2 robots, 8 rocks, %.0f Hz, %d steps x %d repetitions\n", kRate, steps,
              repetitions);
  std::printf("(a) bare Box2D        : median %.0f steps/s, real-time factor %.0f\n", a, a / kRate);
  std::printf("(b) PhysicsWorld+ctrl : median %.0f steps/s, real-time factor %.0f (%zu events)\n",
              b, b / kRate, events);
  std::printf("(b) / (a) = %.3f (target >= 0.75)\n", b / a);
  return 0;
}

}  // namespace
}  // namespace hush

int main(int argc, char** argv) { return hush::Main(argc, argv); }
