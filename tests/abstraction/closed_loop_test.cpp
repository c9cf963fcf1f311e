#include "abstraction/closed_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "abstraction/cell_classification.h"
#include "abstraction/slip_calibration.h"
#include "planning/baseline.h"
#include "planning/execution.h"
#include "planning/transient_program.h"
#include "tests/fixture.h"

namespace hush {
namespace {

constexpr double kRadius = 0.25;  // m
constexpr double kRate = 30.0;    // Hz

RobotSpec Robot(const std::string& name, Vec2 start) {
  RobotSpec robot;
  robot.name = name;
  robot.radius = kRadius;
  robot.start = start;
  return robot;
}

// A world of rows x cols cells of 1 m, its grid game and a policy.
struct Problem {
  PhysicsSpec physics;
  CellGrid grid;
  GridMap map;
  std::vector<GridAgent> agents;
  MarkovGame game;
  ReachAvoidAnalysis analysis;
  Policy policy;
};

PhysicsSpec Physics(int rows, int cols, std::vector<TerrainSpec> terrain,
                    std::vector<RobotSpec> robots) {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {static_cast<double>(cols), static_cast<double>(rows)}};
  spec.rate = kRate;
  spec.terrain = std::move(terrain);
  spec.robots = std::move(robots);
  return spec;
}

// The centre of cell (row, col) of a grid of 1 m cells with `rows` rows.
Vec2 At(int rows, int row, int col) { return {col + 0.5, rows - row - 0.5}; }

// The game on the classified grid with the given local MDPs (default: the
// grid MDP without slip) and the centre-distance rule of the physics.
Problem MakeProblem(PhysicsSpec physics, int rows, int cols, const std::vector<GoalRegion>& goals,
                    std::vector<LocalMdp> mdps = {}) {
  const CellGrid grid{physics.bounds, rows, cols};
  GridMap map = ClassifyCells(grid, physics.terrain).map;
  std::vector<GridAgent> agents = AgentCells(grid, map, physics.robots, goals);
  if (mdps.empty()) mdps.assign(agents.size(), MakeGridMdp(map, 0.0));
  MarkovGame game = MakeGridGame(map, agents, std::move(mdps), PhysicalCollisions(grid, physics));
  ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  return Problem{std::move(physics),  grid,    std::move(map), std::move(agents), std::move(game),
                 std::move(analysis), Policy()};
}

// The same joint action in every transient state.
Policy Constant(const Problem& p, std::vector<int> locals) {
  std::vector<std::vector<PolicyEntry>> rows(p.game.num_joint_states());
  const int action = p.game.EncodeAction(locals);
  for (int s : p.analysis.transient) rows[s] = {{action, 1.0}};
  return Policy(p.game.num_joint_actions(), std::move(rows));
}

// One robot: up or down to the goal's row first, then left or right.
Policy TowardGoal(const Problem& p) {
  std::vector<std::vector<PolicyEntry>> rows(p.game.num_joint_states());
  const GridCell goal = p.agents[0].goal;
  for (int s : p.analysis.transient) {
    const int r = s / p.map.cols, c = s % p.map.cols;
    const int action = r > goal.row ? kUp : r < goal.row ? kDown : c < goal.col ? kRight : kLeft;
    rows[s] = {{action, 1.0}};
  }
  return Policy(p.game.num_joint_actions(), std::move(rows));
}

Policy Greedy(const Problem& p) {
  const TransientTables tables = BuildTransientTables(p.game, p.analysis);
  const MaxReachAvoid values = SolveMaxReachAvoid(p.game, p.analysis, tables);
  return GreedyBaseline(p.game, p.analysis, tables, values);
}

ClosedLoopEpisode RunOne(const Problem& p, const LinkModel& link = LinkModel::Perfect(),
                         ClosedLoopOptions options = {}, EpisodeRecord* record = nullptr) {
  const ClosedLoop loop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, 0.0);
  return loop.RunEpisode(link, options, 0, record);
}

TEST(Summarize, CountsCausesAndDescribesTheClosestApproach) {
  using O = ClosedLoopOutcome;
  const std::vector<ClosedLoopEpisode> episodes = {{O::kSuccess, 4, 10.0, 0, 0, 0.5, false},
                                                   {O::kContact, 2, 5.0, 2, 1, -0.01, true},
                                                   {O::kWater, 3, 7.5, 0, 0, 0.3, false},
                                                   {O::kSuccess, 8, 20.0, 0, 0, 0.1, false},
                                                   {O::kStuck, 9, 22.5, 0, 0, 0.2, false}};
  const ClosedLoopStatistics s = Summarize(episodes);
  EXPECT_EQ(s.episodes, 5);
  EXPECT_EQ(s.successes, 2);
  EXPECT_DOUBLE_EQ(s.rate, 0.4);
  double low, high;
  WilsonInterval(2, 5, low, high);
  EXPECT_DOUBLE_EQ(s.ci_low, low);
  EXPECT_DOUBLE_EQ(s.ci_high, high);
  EXPECT_EQ(s.contact, 1);
  EXPECT_EQ(s.water, 1);
  EXPECT_EQ(s.stuck, 1);
  EXPECT_EQ(s.separation + s.timeout, 0);
  EXPECT_EQ(s.swap_contacts, 1);
  EXPECT_DOUBLE_EQ(s.contacts_per_episode, 0.4);
  EXPECT_DOUBLE_EQ(s.separations_per_episode, 0.2);
  EXPECT_DOUBLE_EQ(s.mean_time_to_goal, 15.0);
  EXPECT_DOUBLE_EQ(s.mean_epochs_to_goal, 6.0);
  // Gaps sorted: -0.01, 0.1, 0.2, 0.3, 0.5; quantile q at position 4 q.
  EXPECT_DOUBLE_EQ(s.closest_gap.min, -0.01);
  EXPECT_DOUBLE_EQ(s.closest_gap.max, 0.5);
  EXPECT_NEAR(s.closest_gap.mean, 1.09 / 5, 1e-15);
  EXPECT_DOUBLE_EQ(s.closest_gap.q25, 0.1);
  EXPECT_DOUBLE_EQ(s.closest_gap.median, 0.2);
  EXPECT_DOUBLE_EQ(s.closest_gap.q75, 0.3);
  EXPECT_NEAR(s.closest_gap.q05, -0.01 + 0.2 * 0.11, 1e-15);
  EXPECT_NEAR(s.closest_gap.q95, 0.3 + 0.8 * 0.2, 1e-15);
  // One robot: every gap is +infinity, and so is every figure of them.
  const ClosedLoopStatistics alone = Summarize({{}, {}});
  EXPECT_EQ(alone.closest_gap.q05, INFINITY);
  EXPECT_EQ(alone.closest_gap.median, INFINITY);
}

TEST(ClosedLoop, OneRobotInOpenSpaceReachesItsGoalInTheManhattanDistance) {
  // 5 x 5 open cells, from (4, 0) to (0, 3): 7 moves, no disturbances.
  Problem p =
      MakeProblem(Physics(5, 5, {}, {Robot("a", At(5, 4, 0))}), 5, 5, {Circle{At(5, 0, 3), 0.3}});
  p.policy = TowardGoal(p);
  const ClosedLoopEpisode episode = RunOne(p);
  EXPECT_EQ(episode.outcome, ClosedLoopOutcome::kSuccess);
  EXPECT_EQ(episode.epochs, 7);
  const double steps_per_epoch = std::lround(DecisionEpoch(p.grid, p.physics) * kRate);
  EXPECT_NEAR(episode.time, 7 * steps_per_epoch / kRate, 1e-9);
  EXPECT_EQ(episode.contacts, 0);
  EXPECT_EQ(episode.closest_gap, INFINITY);
}

TEST(ClosedLoop, HeadOnRobotsFailByContact) {
  // 1 x 3 cells, robots at both ends, both told to enter the middle cell.
  // With min_separation the gap also falls below it first: contact wins.
  PhysicsSpec physics = Physics(1, 3, {}, {Robot("a", At(1, 0, 0)), Robot("b", At(1, 0, 2))});
  physics.min_separation = 0.1;
  Problem p = MakeProblem(physics, 1, 3, {Circle{At(1, 0, 2), 0.3}, Circle{At(1, 0, 0), 0.3}});
  p.policy = Constant(p, {kRight, kLeft});
  const ClosedLoopEpisode episode = RunOne(p);
  EXPECT_EQ(episode.outcome, ClosedLoopOutcome::kContact);
  EXPECT_EQ(episode.epochs, 1);
  EXPECT_GE(episode.contacts, 1);
  EXPECT_GE(episode.separations, 1);
  EXPECT_LE(episode.closest_gap, 0.01);
  EXPECT_FALSE(episode.swap_contact);  // both headed for one cell: the grid sees it
}

TEST(ClosedLoop, ASwapIsAContactTheGridDoesNotSee) {
  // 1 x 4 cells, robots in the middle two, told to exchange their cells.
  Problem p = MakeProblem(Physics(1, 4, {}, {Robot("a", At(1, 0, 1)), Robot("b", At(1, 0, 2))}), 1,
                          4, {Circle{At(1, 0, 2), 0.3}, Circle{At(1, 0, 1), 0.3}});
  p.policy = Constant(p, {kRight, kLeft});
  // The grid: the swap leads straight to the target, no avoid state between.
  const int swapped[2] = {2, 1};
  EXPECT_TRUE(p.game.IsTarget(p.game.EncodeState(swapped)));
  const ClosedLoopEpisode episode = RunOne(p);
  EXPECT_EQ(episode.outcome, ClosedLoopOutcome::kContact);
  EXPECT_TRUE(episode.swap_contact);
}

TEST(ClosedLoop, ARobotCommandedIntoWaterIsAWaterFailure) {
  // 1 x 3 cells, water over the right one; the robot is told to go right.
  Problem p = MakeProblem(
      Physics(1, 3, {{TerrainKind::kWater, Box{{2, 0}, {3, 1}}}}, {Robot("a", At(1, 0, 1))}), 1, 3,
      {Circle{At(1, 0, 0), 0.3}});
  ASSERT_EQ(p.map.terrain[2], Terrain::kWater);
  p.policy = Constant(p, {kRight});
  const ClosedLoopEpisode episode = RunOne(p);
  EXPECT_EQ(episode.outcome, ClosedLoopOutcome::kWater);
  EXPECT_EQ(episode.epochs, 1);
}

TEST(ClosedLoop, HoldingStillIsStuckOrATimeout) {
  Problem p =
      MakeProblem(Physics(2, 2, {}, {Robot("a", At(2, 0, 0))}), 2, 2, {Circle{At(2, 1, 1), 0.3}});
  p.policy = Constant(p, {kStay});
  EXPECT_EQ(RunOne(p, LinkModel::Perfect(), {.stuck_epochs = 6}).outcome,
            ClosedLoopOutcome::kStuck);
  EXPECT_EQ(RunOne(p, LinkModel::Perfect(), {.stuck_epochs = 6}).epochs, 6);
  const ClosedLoopEpisode timeout =
      RunOne(p, LinkModel::Perfect(), {.max_epochs = 4, .stuck_epochs = 0});
  EXPECT_EQ(timeout.outcome, ClosedLoopOutcome::kTimeout);
  EXPECT_EQ(timeout.epochs, 4);
}

TEST(ClosedLoop, AnInvalidActionIsExecutedAsAValidOne) {
  // 1 x 3 corridor: left from the left end (invalid: right or stay, drawn
  // uniformly), then right from the middle to the goal.
  Problem p =
      MakeProblem(Physics(1, 3, {}, {Robot("a", At(1, 0, 0))}), 1, 3, {Circle{At(1, 0, 2), 0.3}});
  p.policy = Policy(p.game.num_joint_actions(), {{{kLeft, 1.0}}, {{kRight, 1.0}}, {}});
  const ClosedLoop loop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, 0.0);
  // Over episodes, the first move comes after a geometric number of stays:
  // P(k epochs) = 2^-(k - 1); the mean is 2 + 1 (the move from the middle).
  const ClosedLoopStatistics s =
      loop.Estimate(LinkModel::Perfect(), {.episodes = 200, .stuck_epochs = 0, .seed = 2});
  EXPECT_EQ(s.successes, 200);
  EXPECT_EQ(s.contacts_per_episode + s.separations_per_episode, 0.0);
  // Epochs - 1 is geometric with p = 1/2: mean 2, variance 2.
  EXPECT_NEAR(s.mean_epochs_to_goal, 3.0, 4.0 * std::sqrt(2.0 / 200));
}

TEST(ClosedLoop, TheGridSlipLeavesADeadEndByItsOnlyWayOut) {
  // 1 x 3 corridor, slip 0.5 on both sides: stay at the left end, right from
  // the middle. A slip is another valid move, so the left end (valid: right,
  // stay) is left with probability 1/2 per epoch, never into its three walls;
  // from the middle a slip goes left or stays. Epochs to the goal from the
  // left end: mean 5, variance 12 (absorbing-chain moments). A displacement
  // in one of 4 random directions would leave the end at 1/8 per epoch.
  const double slip = 0.5;
  PhysicsSpec physics = Physics(1, 3, {}, {Robot("a", At(1, 0, 0))});
  const GridMap map = ClassifyCells(CellGrid{physics.bounds, 1, 3}, physics.terrain).map;
  Problem p =
      MakeProblem(std::move(physics), 1, 3, {Circle{At(1, 0, 2), 0.3}}, {MakeGridMdp(map, slip)});
  p.policy = Policy(p.game.num_joint_actions(), {{{kStay, 1.0}}, {{kRight, 1.0}}, {}});
  const ClosedLoop loop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, slip);
  const long long episodes = 400;
  const ClosedLoopStatistics s = loop.Estimate(
      LinkModel::Perfect(), {.episodes = episodes, .stuck_epochs = 0, .seed = 4, .threads = 1});
  EXPECT_EQ(s.successes, episodes);
  EXPECT_NEAR(s.mean_epochs_to_goal, 5.0, 4.0 * std::sqrt(12.0 / episodes));
  // The waypoint draws are the robot's own: the same figures on 1 and 2 threads.
  const ClosedLoopStatistics two = loop.Estimate(
      LinkModel::Perfect(), {.episodes = episodes, .stuck_epochs = 0, .seed = 4, .threads = 2});
  EXPECT_EQ(two, s);
}

TEST(ClosedLoop, RecordsPosesBeliefsAndLinks) {
  // 3 x 3 cells, a mountain in the middle; robots in opposite corners swap
  // them by line of sight, which the mountain blocks on the diagonal.
  Problem p = MakeProblem(Physics(3, 3, {{TerrainKind::kMountain, Box{{1, 1}, {2, 2}}}},
                                  {Robot("a", At(3, 0, 0)), Robot("b", At(3, 2, 2))}),
                          3, 3, {Circle{At(3, 2, 2), 0.3}, Circle{At(3, 0, 0), 0.3}});
  p.policy = Greedy(p);
  EpisodeRecord record;
  const ClosedLoopEpisode episode =
      RunOne(p, LinkModel::LineOfSight(10.0), {.frame_every = 3}, &record);
  ASSERT_EQ(static_cast<int>(record.epochs.size()), episode.epochs);
  ASSERT_GE(episode.epochs, 1);
  // At the start the diagonal is blocked: the link is down, and robot 0
  // believes robot 1 where it started (the centre of its cell).
  const EpochEntry& first = record.epochs[0];
  ASSERT_EQ(first.links.size(), 1u);
  EXPECT_EQ(first.links[0], 0);
  EXPECT_EQ(first.believed[0 * 2 + 1], At(3, 2, 2));
  EXPECT_EQ(first.believed[0 * 2 + 0], At(3, 0, 0));
  // Frames every third step from step 0.
  EXPECT_EQ(record.frame_every, 3);
  const double steps = std::lround(DecisionEpoch(p.grid, p.physics) * kRate) * episode.epochs;
  EXPECT_EQ(record.frame_count, static_cast<int>(steps) / 3 + 1);
}

TEST(ClosedLoop, LinkModelsDecideAsDocumented) {
  // Two robots that hold still for 300 epochs: the record shows the links.
  Problem p = MakeProblem(Physics(1, 4, {}, {Robot("a", At(1, 0, 0)), Robot("b", At(1, 0, 3))}), 1,
                          4, {Circle{At(1, 0, 1), 0.3}, Circle{At(1, 0, 2), 0.3}});
  p.policy = Constant(p, {kStay, kStay});
  const ClosedLoopOptions options{.max_epochs = 300, .stuck_epochs = 0, .epoch_duration = 0.1};
  auto links = [&](const LinkModel& link) {
    EpisodeRecord record;
    RunOne(p, link, options, &record);
    std::vector<int> up;
    for (const EpochEntry& e : record.epochs) up.push_back(e.links[0]);
    return up;
  };
  const std::vector<int> never = links(LinkModel::Never());
  EXPECT_EQ(std::count(never.begin(), never.end(), 1), 0);
  const std::vector<int> perfect = links(LinkModel::Perfect());
  EXPECT_EQ(std::count(perfect.begin(), perfect.end(), 0), 0);
  // Bernoulli(0.3): down at 30% of the epochs (4 standard errors).
  const std::vector<int> bernoulli = links(LinkModel::Bernoulli(0.3));
  ASSERT_EQ(bernoulli.size(), 300u);
  const double down = std::count(bernoulli.begin(), bernoulli.end(), 0) / 300.0;
  EXPECT_NEAR(down, 0.3, 4.0 * std::sqrt(0.3 * 0.7 / 300));
  // Geometric loss: up, then down for good.
  const std::vector<int> loss = links(LinkModel::GeometricLoss(0.05));
  EXPECT_TRUE(std::is_sorted(loss.rbegin(), loss.rend()));
  EXPECT_EQ(loss.front(), 1);
  EXPECT_EQ(loss.back(), 0);
  // Line of sight with a 2 m range: the robots are 3 m apart.
  const std::vector<int> far = links(LinkModel::LineOfSight(2.0));
  EXPECT_EQ(std::count(far.begin(), far.end(), 1), 0);
  EXPECT_THROW(links(LinkModel::Bernoulli(1.5)), std::invalid_argument);
}

TEST(ClosedLoop, RejectsAGameThatDoesNotFitThePhysics) {
  Problem p =
      MakeProblem(Physics(1, 3, {}, {Robot("a", At(1, 0, 0))}), 1, 3, {Circle{At(1, 0, 2), 0.3}});
  p.policy = Constant(p, {kStay});
  PhysicsSpec moved = p.physics;
  moved.robots[0].start = At(1, 0, 1);  // not the game's initial cell
  EXPECT_THROW(ClosedLoop(moved, p.grid, p.map, p.game, p.analysis, p.policy, 0.0),
               std::invalid_argument);
  PhysicsSpec two = p.physics;
  two.robots.push_back(Robot("b", At(1, 0, 2)));
  EXPECT_THROW(ClosedLoop(two, p.grid, p.map, p.game, p.analysis, p.policy, 0.0),
               std::invalid_argument);
  const CellGrid other{p.grid.bounds, 1, 2};
  EXPECT_THROW(ClosedLoop(p.physics, other, p.map, p.game, p.analysis, p.policy, 0.0),
               std::invalid_argument);
  EXPECT_THROW(ClosedLoop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, 1.0),
               std::invalid_argument);
}

// Two robots passing each other in adjacent lanes between water, with slip.
Problem Lanes(int trials) {
  //   row 0: W  W  M  W  W
  //   row 1: S1 .  .  .  G1
  //   row 2: G2 .  .  .  S2
  //   row 3: W  W  M  W  W
  // A slip toward the water drowns a robot, one toward the other lane may
  // put both robots in one cell; a slip toward a mountain or a wall is none.
  PhysicsSpec physics = Physics(4, 5,
                                {{TerrainKind::kWater, Box{{0, 3}, {2, 4}}},
                                 {TerrainKind::kMountain, Box{{2, 3}, {3, 4}}},
                                 {TerrainKind::kWater, Box{{3, 3}, {5, 4}}},
                                 {TerrainKind::kWater, Box{{0, 0}, {2, 1}}},
                                 {TerrainKind::kMountain, Box{{2, 0}, {3, 1}}},
                                 {TerrainKind::kWater, Box{{3, 0}, {5, 1}}}},
                                {Robot("a", At(4, 1, 0)), Robot("b", At(4, 2, 4))});
  physics.min_separation = 0.1;
  physics.disturbances = {.slip_probability = 0.1, .slip_distance = 1.0, .slip_directions = 4};
  const CellGrid grid{physics.bounds, 4, 5};
  const GridMap map = ClassifyCells(grid, physics.terrain).map;
  // Both robots are alike: one calibration serves both.
  const SlipCalibration calibration =
      CalibrateSlip(physics, 0, grid, map, {.trials = trials, .seed = 5});
  Problem p = MakeProblem(physics, 4, 5, {Circle{At(4, 1, 4), 0.3}, Circle{At(4, 2, 0), 0.3}},
                          {calibration.mdp, calibration.mdp});
  p.policy = Greedy(p);
  return p;
}

TEST(ClosedLoop, SameStatisticsWhateverTheThreadCountAndTheSeedMatters) {
  const Problem p = Lanes(20);
  const ClosedLoop loop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, 0.0);
  auto figures = [&](int threads, std::uint64_t seed) {
    const ClosedLoopStatistics s = loop.Estimate(
        LinkModel::Bernoulli(0.5), {.episodes = 40, .seed = seed, .threads = threads});
    return std::vector<double>{static_cast<double>(s.successes),
                               static_cast<double>(s.contact),
                               static_cast<double>(s.separation),
                               static_cast<double>(s.water),
                               static_cast<double>(s.stuck),
                               static_cast<double>(s.timeout),
                               static_cast<double>(s.swap_contacts),
                               s.contacts_per_episode,
                               s.separations_per_episode,
                               s.closest_gap.mean,
                               s.closest_gap.min,
                               s.closest_gap.median,
                               s.mean_time_to_goal};
  };
  const std::vector<double> one = figures(1, 3);
  EXPECT_EQ(one, figures(2, 3));
  EXPECT_EQ(one, figures(3, 3));
  EXPECT_NE(one, figures(1, 4));
}

TEST(ClosedLoop, PhysicsSuccessAgreesWithTheCalibratedGrid) {
  // Slip calibrated from the same physics (K trials per row); full
  // communication. The difference of the two estimates has the variances of
  // the physics sample, the grid sample and (roughly, each episode using
  // each calibrated row at most a few times) the calibration, p (1 - p) / K.
  const int trials = 400;
  const Problem p = Lanes(trials);
  const long long physics_episodes = 300, grid_episodes = 20000;
  const ClosedLoop loop(p.physics, p.grid, p.map, p.game, p.analysis, p.policy, 0.0);
  const ClosedLoopStatistics physics =
      loop.Estimate(LinkModel::Perfect(), {.episodes = physics_episodes, .seed = 21});
  const PolicyExecutor executor(p.game, p.analysis, p.policy);
  const SuccessEstimate grid =
      executor.Estimate(CommunicationModel::Full(), {.episodes = grid_episodes, .seed = 22});
  const double v = 0.5 * (physics.rate + grid.rate);
  const double tolerance =
      3.0 * std::sqrt(std::max(v * (1 - v), 0.01) *
                      (1.0 / physics_episodes + 1.0 / grid_episodes + 1.0 / trials));
  std::printf(
      "physics %.4f [%.4f, %.4f] (contact %lld, separation %lld, water %lld, stuck %lld, "
      "timeout %lld, swaps %lld), grid %.4f (collision %lld, water %lld), tolerance %.4f\n",
      physics.rate, physics.ci_low, physics.ci_high, physics.contact, physics.separation,
      physics.water, physics.stuck, physics.timeout, physics.swap_contacts, grid.rate,
      grid.collisions, grid.water, tolerance);
  EXPECT_NEAR(physics.rate, grid.rate, tolerance);
  // Failures happen on both sides: the comparison is not 1 against 1.
  EXPECT_LT(grid.rate, 0.98);
  EXPECT_GT(physics.episodes - physics.successes, 0);
}

}  // namespace
}  // namespace hush
