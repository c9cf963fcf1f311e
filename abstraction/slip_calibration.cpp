#include "abstraction/slip_calibration.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "abstraction/physics_slip.h"
#include "base/parallel.h"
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

// The free cells a closed-loop epoch may come from into `cell`: the cell
// itself (its stay), then, in increasing cell index, each free neighbour from
// which the opposite move leads into it.
std::vector<int> EntriesOf(const GridMap& map, int cell) {
  constexpr std::pair<int, int> kToAndBack[] = {
      {kUp, kDown}, {kLeft, kRight}, {kRight, kLeft}, {kDown, kUp}};
  std::vector<int> entries{cell};
  for (const auto& [to, back] : kToAndBack) {
    const int from = GridDestination(map, cell, to);
    if (from < 0 || map.terrain[from] != Terrain::kFree) continue;
    if (GridDestination(map, from, back) == cell) entries.push_back(from);
  }
  return entries;
}

// What one trial's epochs share.
struct Trial {
  const PhysicsSpec& spec;
  const CellGrid& grid;
  const GridMap& map;
  const LocalMdp& targets;  // MakeGridMdp(map, grid_slip)
  double duration;          // s per epoch
};

// Runs one epoch of robot 0 in `world` toward the centre of `target`, its
// disturbances drawn from `stream`; returns the water cell it ended in, or -1.
int RunTrialEpoch(const Trial& t, PhysicsWorld& world, int target, RandomStream& stream) {
  std::vector<WaypointController> controller;
  controller.emplace_back(t.spec.robots[0].limits, t.spec.disturbances, stream);
  controller[0].SetTarget(t.grid.Centre(target));
  const std::size_t first_event = world.events().size();
  RunEpoch(world, controller, {.duration = t.duration, .stop_at_event = true});
  stream = controller[0].stream();
  for (std::size_t k = first_event; k < world.events().size(); ++k) {
    const PhysicsEvent& event = world.events()[k];
    if (event.kind == EventKind::kWaterEntry) return WaterCell(t.grid, t.map, event.position);
  }
  return -1;
}

// The world a trial in `cell` starts from: after a first epoch from one of
// `entries` that ended dry in `cell`, or at rest at its centre.
PhysicsWorld StartOfTrial(const Trial& t, int cell, const std::vector<int>& entries,
                          RandomStream& stream) {
  PhysicsSpec spec = t.spec;
  for (int attempt = 0; attempt < kEntryAttempts; ++attempt) {
    spec.robots[0].start = t.grid.Centre(entries[stream.Below(static_cast<int>(entries.size()))]);
    PhysicsWorld world(spec);
    const bool dry = RunTrialEpoch(t, world, cell, stream) < 0;
    if (dry && ObservedCell(t.grid, t.map, world.Position(RobotId{0})) == cell) return world;
  }
  spec.robots[0].start = t.grid.Centre(cell);
  return PhysicsWorld(spec);
}

// K trials of (cell, action), drawing from `stream` (header comment).
Batch RunBatch(const Trial& t, int cell, int action, int trials, RandomStream stream) {
  const std::vector<int> entries = EntriesOf(t.map, cell);
  Batch batch;
  for (int k = 0; k < trials; ++k) {
    PhysicsWorld world = StartOfTrial(t, cell, entries, stream);
    const int target = DrawTargetCell(t.targets, cell, action, stream);
    int end = RunTrialEpoch(t, world, target, stream);
    if (end >= 0) {
      ++batch.water;
    } else {
      end = ObservedCell(t.grid, t.map, world.Position(RobotId{0}));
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
  if (!(options.grid_slip >= 0.0 && options.grid_slip < 1.0)) {
    throw std::invalid_argument("CalibrateSlip: grid_slip must be in [0, 1)");
  }
}

// Whether (cell, action) is a row the trials run: a free cell's valid action.
bool RunsTrials(const GridMap& map, int cell, int action) {
  return map.terrain[cell] == Terrain::kFree && GridDestination(map, cell, action) >= 0;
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

SlipCalibration CalibrationFromCounts(const GridMap& map, int trials, double epoch_duration,
                                      std::vector<std::vector<CellCount>> counts,
                                      std::vector<int> water_entries) {
  const int cells = map.rows * map.cols;
  const int rows = cells * kNumGridActions;
  if (static_cast<int>(counts.size()) != rows || static_cast<int>(water_entries.size()) != rows) {
    throw std::invalid_argument("CalibrationFromCounts: one count list per (cell, action) needed");
  }
  // Frequencies; invalid actions mix the valid rows; terrain cells loop.
  std::vector<std::vector<Successor>> successors(rows);
  for (int cell = 0; cell < cells; ++cell) {
    const int first = cell * kNumGridActions;
    if (map.terrain[cell] != Terrain::kFree) {
      for (int a = 0; a < kNumGridActions; ++a) successors[first + a] = {{cell, 1.0}};
      continue;
    }
    std::map<int, double> mixture;
    int valid = 0;
    for (int a = 0; a < kNumGridActions; ++a) {
      if (!RunsTrials(map, cell, a)) continue;
      ++valid;
      int total = 0;
      for (const CellCount& c : counts[first + a]) {
        successors[first + a].push_back({c.cell, static_cast<double>(c.count) / trials});
        mixture[c.cell] += c.count;
        total += c.count;
      }
      if (total != trials) {
        throw std::invalid_argument("CalibrationFromCounts: a row does not count every trial");
      }
    }
    for (int a = 0; a < kNumGridActions; ++a) {
      if (RunsTrials(map, cell, a)) continue;
      for (const auto& [end, count] : mixture) {
        successors[first + a].push_back({end, count / (static_cast<double>(valid) * trials)});
      }
    }
  }
  return SlipCalibration{LocalMdp(cells, kNumGridActions, successors), trials, epoch_duration,
                         std::move(counts), std::move(water_entries)};
}

SlipCalibration CalibrateSlip(const PhysicsSpec& physics, int robot, const CellGrid& grid,
                              const GridMap& map, const CalibrationOptions& options) {
  CheckInput(physics, robot, grid, map, options);
  const PhysicsSpec spec = AloneSpec(physics, robot);
  CheckCentres(spec, grid, map);
  const double duration =
      options.epoch_duration > 0.0 ? options.epoch_duration : DecisionEpoch(grid, spec);
  const LocalMdp targets = MakeGridMdp(map, options.grid_slip);
  const Trial trial{spec, grid, map, targets, duration};
  const int rows = grid.cell_count() * kNumGridActions;
  long long total = 0;
  for (int row = 0; row < rows; ++row) {
    total += RunsTrials(map, row / kNumGridActions, row % kNumGridActions) ? 1 : 0;
  }

  // The trials of every free cell's valid actions, one batch per row.
  std::vector<Batch> batches(rows);
  std::atomic<long long> done{0};
  ParallelFor(rows, options.threads, 1, [&](long long begin, long long end) {
    for (long long row = begin; row < end; ++row) {
      const int cell = static_cast<int>(row / kNumGridActions);
      const int action = static_cast<int>(row % kNumGridActions);
      if (!RunsTrials(map, cell, action)) continue;
      batches[row] = RunBatch(trial, cell, action, options.trials,
                              RandomStream::For(options.seed, static_cast<std::uint64_t>(row)));
      const long long finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (options.progress) options.progress(finished, total);
    }
  });

  std::vector<std::vector<CellCount>> counts(rows);
  std::vector<int> water(rows, 0);
  for (int row = 0; row < rows; ++row) {
    for (const auto& [end, count] : batches[row].ends) counts[row].push_back({end, count});
    water[row] = batches[row].water;
  }
  return CalibrationFromCounts(map, options.trials, duration, std::move(counts), std::move(water));
}

}  // namespace hush
