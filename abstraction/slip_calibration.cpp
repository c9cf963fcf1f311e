#include "abstraction/slip_calibration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "planning/internal/parallel.h"
#include "sim/epoch.h"

namespace hush {
namespace {

std::string CellName(const CellGrid& grid, int cell) {
  return "cell (row " + std::to_string(cell / grid.cols) + ", col " +
         std::to_string(cell % grid.cols) + ")";
}

// The cell a trial that entered water at `point` ends in (header comment).
int WaterCell(const CellGrid& grid, const GridMap& map, Vec2 point) {
  const int cell = grid.CellOf(point);
  if (map.terrain[cell] == Terrain::kWater) return cell;
  const int water =
      NearestAround(grid, map, cell, point, [](Terrain t) { return t == Terrain::kWater; });
  return water >= 0 ? water : ObservedCell(grid, map, point);
}

// The physics of one robot alone: `physics` with only that robot.
PhysicsSpec AloneSpec(const PhysicsSpec& physics, int robot) {
  PhysicsSpec spec = physics;
  spec.robots = {physics.robots[robot]};
  spec.min_separation = 0.0;
  return spec;
}

struct Batch {
  std::map<int, int> ends;  // end cell -> trials
  int water = 0;
};

// K trials from the centre of `cell` toward the centre of `destination`.
Batch RunBatch(PhysicsSpec spec, const CellGrid& grid, const GridMap& map, int cell,
               int destination, double duration, int trials, RandomStream stream) {
  spec.robots[0].start = grid.Centre(cell);
  const Vec2 target = grid.Centre(destination);
  Batch batch;
  for (int k = 0; k < trials; ++k) {
    PhysicsWorld world(spec);
    std::vector<WaypointController> controller;
    controller.emplace_back(spec.robots[0].limits, spec.disturbances, stream);
    controller[0].SetTarget(target);
    RunEpoch(world, controller, {.duration = duration, .stop_at_event = true});
    stream = controller[0].stream();
    int end = -1;
    for (const PhysicsEvent& event : world.events()) {
      if (event.kind == EventKind::kWaterEntry) end = WaterCell(grid, map, event.position);
    }
    if (end >= 0) {
      ++batch.water;
    } else {
      end = ObservedCell(grid, map, world.Position(RobotId{0}));
    }
    ++batch.ends[end];
  }
  return batch;
}

void CheckInput(const PhysicsSpec& physics, int robot, const CellGrid& grid, const GridMap& map,
                const CalibrationOptions& options) {
  CheckCellGrid(grid);
  if (robot < 0 || robot >= static_cast<int>(physics.robots.size())) {
    throw std::invalid_argument("CalibrateSlip: no robot " + std::to_string(robot));
  }
  if (map.rows != grid.rows || map.cols != grid.cols ||
      map.terrain.size() != static_cast<std::size_t>(grid.cell_count())) {
    throw std::invalid_argument("CalibrateSlip: the map does not match the grid");
  }
  if (options.trials < 1) throw std::invalid_argument("CalibrateSlip: trials must be >= 1");
  if (!std::isfinite(options.epoch_duration) || options.epoch_duration < 0.0) {
    throw std::invalid_argument("CalibrateSlip: epoch_duration must be >= 0 s");
  }
}

// Throws, naming the cell, when the robot cannot stand at a free cell's centre.
void CheckCentres(const PhysicsSpec& spec, const CellGrid& grid, const GridMap& map) {
  PhysicsSpec placed = spec;
  for (int cell = 0; cell < grid.cell_count(); ++cell) {
    if (map.terrain[cell] != Terrain::kFree) continue;
    placed.robots[0].start = grid.Centre(cell);
    try {
      PhysicsWorld world(placed);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("CalibrateSlip: " + CellName(grid, cell) +
                                  " is free, but the robot cannot stand at its centre (" +
                                  error.what() +
                                  "); raise the coverage threshold or refine the grid");
    }
  }
}

}  // namespace

double DecisionEpoch(const CellGrid& grid, const PhysicsSpec& physics) {
  if (physics.robots.empty()) throw std::invalid_argument("DecisionEpoch: no robots");
  const double move =
      std::max(grid.cell_width(), grid.cell_height()) + physics.disturbances.slip_distance;
  double epoch = 0.0;
  for (const RobotSpec& robot : physics.robots) {
    epoch =
        std::max(epoch, WaypointController::MinimumEpoch(move, robot.limits, 1.0 / physics.rate));
  }
  return epoch;
}

SlipCalibration CalibrateSlip(const PhysicsSpec& physics, int robot, const CellGrid& grid,
                              const GridMap& map, const CalibrationOptions& options) {
  CheckInput(physics, robot, grid, map, options);
  const PhysicsSpec spec = AloneSpec(physics, robot);
  CheckCentres(spec, grid, map);
  const double duration =
      options.epoch_duration > 0.0 ? options.epoch_duration : DecisionEpoch(grid, spec);
  const int cells = grid.cell_count();
  const int rows = cells * kNumGridActions;

  // The trials of every free cell's valid actions, one batch per row.
  std::vector<Batch> batches(rows);
  internal::ParallelFor(rows, options.threads, 1, [&](long long begin, long long end) {
    for (long long row = begin; row < end; ++row) {
      const int cell = static_cast<int>(row / kNumGridActions);
      const int action = static_cast<int>(row % kNumGridActions);
      const int destination = GridDestination(map, cell, action);
      if (map.terrain[cell] != Terrain::kFree || destination < 0) continue;
      batches[row] = RunBatch(spec, grid, map, cell, destination, duration, options.trials,
                              RandomStream::For(options.seed, static_cast<std::uint64_t>(row)));
    }
  });

  // Frequencies; invalid actions mix the valid rows; terrain cells loop.
  std::vector<std::vector<Successor>> successors(rows);
  std::vector<std::vector<CellCount>> counts(rows);
  std::vector<int> water(rows, 0);
  for (int cell = 0; cell < cells; ++cell) {
    const int first = cell * kNumGridActions;
    if (map.terrain[cell] != Terrain::kFree) {
      for (int a = 0; a < kNumGridActions; ++a) successors[first + a] = {{cell, 1.0}};
      continue;
    }
    std::map<int, double> mixture;
    int valid = 0;
    for (int a = 0; a < kNumGridActions; ++a) {
      if (GridDestination(map, cell, a) < 0) continue;
      ++valid;
      for (const auto& [end, count] : batches[first + a].ends) {
        counts[first + a].push_back({end, count});
        successors[first + a].push_back({end, static_cast<double>(count) / options.trials});
        mixture[end] += count;
      }
      water[first + a] = batches[first + a].water;
    }
    for (int a = 0; a < kNumGridActions; ++a) {
      if (GridDestination(map, cell, a) >= 0) continue;
      for (const auto& [end, count] : mixture) {
        successors[first + a].push_back(
            {end, count / (static_cast<double>(valid) * options.trials)});
      }
    }
  }
  return SlipCalibration{LocalMdp(cells, kNumGridActions, successors), options.trials, duration,
                         std::move(counts), std::move(water)};
}

}  // namespace hush
