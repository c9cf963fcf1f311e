#include "abstraction/slip_calibration.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "abstraction/cell_classification.h"

namespace hush {
namespace {

// A rows x cols world of 1 m cells with one robot (radius 0.25 m, 1 m/s,
// 2 m/s^2) and the given terrain; physics at 20 Hz keeps the tests quick.
PhysicsSpec World(int rows, int cols, std::vector<TerrainSpec> terrain = {}) {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {static_cast<double>(cols), static_cast<double>(rows)}};
  spec.rate = 20.0;
  spec.terrain = std::move(terrain);
  RobotSpec robot;
  robot.name = "a";
  robot.start = {0.5, 0.5};
  spec.robots = {robot};
  return spec;
}

CellGrid GridOf(const PhysicsSpec& spec, int rows, int cols) { return {spec.bounds, rows, cols}; }

double Probability(const LocalMdp& mdp, int s, int a, int next) {
  double p = 0.0;
  for (const Successor& x : mdp.Successors(s, a)) {
    if (x.state == next) p += x.probability;
  }
  return p;
}

TEST(DecisionEpoch, CoversAMoveAndASlip) {
  PhysicsSpec spec = World(2, 2);
  const CellGrid grid = GridOf(spec, 2, 2);
  EXPECT_DOUBLE_EQ(DecisionEpoch(grid, spec),
                   WaypointController::MinimumEpoch(1.0, spec.robots[0].limits, 0.05));
  spec.disturbances.slip_distance = 1.0;
  EXPECT_DOUBLE_EQ(DecisionEpoch(grid, spec),
                   WaypointController::MinimumEpoch(2.0, spec.robots[0].limits, 0.05));
}

TEST(CalibrateSlip, WithoutDisturbancesItIsTheGridMdpWithoutSlip) {
  // 3 x 4 cells, a mountain over cell (1, 1) and one over (0, 3): the valid
  // moves land on their destinations, the invalid ones mix the valid rows,
  // which is MakeGridMdp's uniform spread.
  const PhysicsSpec spec = World(3, 4,
                                 {{TerrainKind::kMountain, Box{{1, 1}, {2, 2}}},
                                  {TerrainKind::kMountain, Box{{3, 2}, {4, 3}}}});
  const CellGrid grid = GridOf(spec, 3, 4);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  const SlipCalibration calibration = CalibrateSlip(spec, 0, grid, map, {.trials = 3});
  const LocalMdp expected = MakeGridMdp(map, 0.0);
  for (int s = 0; s < grid.cell_count(); ++s) {
    for (int a = 0; a < kNumGridActions; ++a) {
      for (int next = 0; next < grid.cell_count(); ++next) {
        EXPECT_NEAR(Probability(calibration.mdp, s, a, next), Probability(expected, s, a, next),
                    1e-12)
            << "cell " << s << " action " << a << " next " << next;
      }
    }
  }
  // Counts: every valid row ran K trials; invalid rows and mountains none.
  const int row = (1 * 4 + 0) * kNumGridActions;           // cell (1, 0)
  ASSERT_EQ(calibration.counts[row + kRight].size(), 0u);  // into the mountain
  ASSERT_EQ(calibration.counts[row + kUp].size(), 1u);
  EXPECT_EQ(calibration.counts[row + kUp][0].cell, 0 * 4 + 0);
  EXPECT_EQ(calibration.counts[row + kUp][0].count, 3);
  EXPECT_TRUE(calibration.counts[(1 * 4 + 1) * kNumGridActions + kStay].empty());
}

TEST(CalibrateSlip, RecoversAFivePercentSlipOnOpenCells) {
  // Slip: with probability 0.05 the epoch's target moves one cell along an
  // axis, so the robot ends in a neighbour of the destination. On rows whose
  // destination has all four neighbours on the map (stay from the 3 x 3
  // interior, moves into it), every slip ends off the destination.
  PhysicsSpec spec = World(5, 5);
  spec.disturbances = {.slip_probability = 0.05, .slip_distance = 1.0, .slip_directions = 4};
  const CellGrid grid = GridOf(spec, 5, 5);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  const int trials = 200;
  const SlipCalibration calibration =
      CalibrateSlip(spec, 0, grid, map, {.trials = trials, .seed = 7});
  long long pooled = 0, off_target = 0;
  for (int cell = 0; cell < grid.cell_count(); ++cell) {
    for (int a = 0; a < kNumGridActions; ++a) {
      const int destination = GridDestination(map, cell, a);
      if (destination < 0) continue;
      const int r = destination / 5, c = destination % 5;
      if (r < 1 || r > 3 || c < 1 || c > 3) continue;
      pooled += trials;
      off_target +=
          trials - std::lround(trials * Probability(calibration.mdp, cell, a, destination));
    }
  }
  ASSERT_EQ(pooled, (9 + 36) * trials);
  // Four standard errors of a Bernoulli(0.05) mean over the pooled trials.
  const double tolerance = 4.0 * std::sqrt(0.05 * 0.95 / pooled);
  ASSERT_LE(tolerance, 0.01);
  EXPECT_NEAR(static_cast<double>(off_target) / pooled, 0.05, tolerance);
  EXPECT_GT(off_target, 0);
}

TEST(CalibrateSlip, TrialsStartAsClosedLoopEpochsStart) {
  // 1 x 3 corridor, no disturbances, epochs of 1 s (a rest-to-rest move of
  // 1 m needs 1.65 s): an epoch ends with the robot still moving. From rest
  // at the middle's centre, left reaches the left cell. A trial starts after
  // an epoch into the middle, from one of its 3 entries uniformly: from the
  // left cell the robot arrives moving right and, reversing, ends the left
  // move still in the middle; from the right cell or the stay it gets there.
  const PhysicsSpec spec = World(1, 3);
  const CellGrid grid = GridOf(spec, 1, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  const int trials = 300;
  const SlipCalibration c =
      CalibrateSlip(spec, 0, grid, map, {.trials = trials, .epoch_duration = 1.0, .seed = 3});
  const double p = Probability(c.mdp, 1, kLeft, 0);
  EXPECT_NEAR(p, 2.0 / 3.0, 4.0 * std::sqrt(2.0 / 9.0 / trials));
  EXPECT_NEAR(Probability(c.mdp, 1, kLeft, 1), 1.0 - p, 1e-12);
  // Right from the left end: every entry (the middle, the stay) arrives at
  // rest or moving left, never carrying the robot past the right cell.
  EXPECT_GT(Probability(c.mdp, 0, kRight, 1), 0.0);
}

TEST(CalibrateSlip, TheGridSlipIsPartOfTheTrials) {
  // With the physics' grid slip the trials' targets are drawn as the closed
  // loop draws them: from the left end of a 1 x 3 corridor (valid: right,
  // stay) a stay slips to the middle with probability slip.
  const PhysicsSpec spec = World(1, 3);
  const CellGrid grid = GridOf(spec, 1, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  const int trials = 400;
  const double slip = 0.2;
  const SlipCalibration c =
      CalibrateSlip(spec, 0, grid, map, {.trials = trials, .seed = 4, .grid_slip = slip});
  EXPECT_NEAR(Probability(c.mdp, 0, kStay, 1), slip, 4.0 * std::sqrt(slip * (1 - slip) / trials));
  EXPECT_NEAR(Probability(c.mdp, 1, kStay, 0) + Probability(c.mdp, 1, kStay, 2), slip,
              4.0 * std::sqrt(slip * (1 - slip) / trials));
  EXPECT_THROW(CalibrateSlip(spec, 0, grid, map, {.grid_slip = 1.0}), std::invalid_argument);
}

TEST(CalibrateSlip, ReportsItsProgressByRow) {
  const PhysicsSpec spec = World(1, 3);
  const CellGrid grid = GridOf(spec, 1, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  std::atomic<long long> calls{0}, last_total{0};
  CalibrationOptions options{.trials = 2, .threads = 2};
  options.progress = [&](long long, long long total) {
    ++calls;
    last_total = total;
  };
  CalibrateSlip(spec, 0, grid, map, options);
  EXPECT_EQ(calls, 2 + 3 + 2);  // valid actions of the three cells
  EXPECT_EQ(last_total, 7);
}

TEST(CalibrateSlip, SameResultWhateverTheThreadCountAndSeedMatters) {
  PhysicsSpec spec = World(2, 3);
  spec.disturbances = {.velocity_noise = 0.3, .slip_probability = 0.3, .slip_distance = 1.0};
  const CellGrid grid = GridOf(spec, 2, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  auto ends = [&](int threads, std::uint64_t seed) {
    const SlipCalibration c =
        CalibrateSlip(spec, 0, grid, map, {.trials = 20, .seed = seed, .threads = threads});
    std::vector<int> flat;
    for (const auto& row : c.counts) {
      for (const CellCount& x : row) flat.insert(flat.end(), {x.cell, x.count});
      flat.push_back(-1);
    }
    return flat;
  };
  const std::vector<int> one = ends(1, 3);
  EXPECT_EQ(one, ends(2, 3));
  EXPECT_EQ(one, ends(3, 3));
  EXPECT_NE(one, ends(1, 4));
}

TEST(CalibrateSlip, SlipIntoWaterEndsInTheWaterCell) {
  // 1 x 3 cells, water over the right cell: slips from the middle cell's
  // stay reach it (slip_directions 4: right with probability 1/4).
  PhysicsSpec spec = World(1, 3, {{TerrainKind::kWater, Box{{2, 0}, {3, 1}}}});
  spec.disturbances = {.slip_probability = 1.0, .slip_distance = 1.0, .slip_directions = 4};
  const CellGrid grid = GridOf(spec, 1, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  ASSERT_EQ(map.terrain[2], Terrain::kWater);
  const SlipCalibration calibration = CalibrateSlip(spec, 0, grid, map, {.trials = 200});
  const int row = 1 * kNumGridActions + kStay;
  const double p = Probability(calibration.mdp, 1, kStay, 2);
  EXPECT_NEAR(p, 0.25, 4.0 * std::sqrt(0.25 * 0.75 / 200));
  EXPECT_EQ(calibration.water_entries[row], std::lround(200 * p));
  // Water cells keep their self loops.
  EXPECT_DOUBLE_EQ(Probability(calibration.mdp, 2, kLeft, 2), 1.0);
}

TEST(CalibrateSlip, RejectsAFreeCellWhoseCentreIsBlocked) {
  // A mountain over 30% of cell (0, 1), across its centre: free, unusable.
  const PhysicsSpec spec = World(1, 3, {{TerrainKind::kMountain, Box{{1.35, 0}, {1.65, 1}}}});
  const CellGrid grid = GridOf(spec, 1, 3);
  const GridMap map = ClassifyCells(grid, spec.terrain).map;
  ASSERT_EQ(map.terrain[1], Terrain::kFree);
  try {
    CalibrateSlip(spec, 0, grid, map, {.trials = 1});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("cell (row 0, col 1)"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(CalibrateSlip(spec, 1, grid, map), std::invalid_argument);
  EXPECT_THROW(CalibrateSlip(spec, 0, grid, map, {.trials = 0}), std::invalid_argument);
  EXPECT_THROW(CalibrateSlip(spec, 0, GridOf(spec, 1, 2), map), std::invalid_argument);
}

}  // namespace
}  // namespace hush
