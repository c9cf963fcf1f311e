// The rule same_cell_or_swap (MarkovGame::swaps_collide) against a brute
// force: the joint transitions listed one by one from the local rows, with
// every step that exchanges two agents' cells sent to a collision sink. The
// brute force shares nothing with the kernels but LocalMdp::Successors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "planning/baseline.h"
#include "planning/execution.h"
#include "planning/gridworld.h"
#include "planning/occupancy.h"
#include "planning/reach_avoid.h"
#include "planning/transient_program.h"
#include "tests/fixture.h"

namespace hush {
namespace {

constexpr int kSink = -1;  // the collision a swapping step is

struct ExplicitStep {
  int next = 0;  // joint state, or kSink
  double probability = 0.0;
};

// Local states of joint state s (agent 0 most significant), by division.
std::vector<int> Digits(long long index, int agents, int base) {
  std::vector<int> digits(agents);
  for (int i = agents - 1; i >= 0; --i) {
    digits[i] = static_cast<int>(index % base);
    index /= base;
  }
  return digits;
}

// Every joint step of (s, a), enumerated over the product of the local rows.
std::vector<ExplicitStep> ExplicitSuccessors(const MarkovGame& game, int s, int a) {
  const int n = game.num_agents();
  const int cells = game.agent(0).num_states();
  const std::vector<int> from = Digits(s, n, cells);
  const std::vector<int> action = Digits(a, n, game.agent(0).num_actions());
  std::vector<ExplicitStep> steps = {{0, 1.0}};
  std::vector<std::vector<int>> to = {{}};
  for (int i = 0; i < n; ++i) {
    std::vector<ExplicitStep> longer;
    std::vector<std::vector<int>> longer_to;
    for (size_t k = 0; k < steps.size(); ++k) {
      for (const Successor& next : game.agent(i).Successors(from[i], action[i])) {
        longer.push_back(
            {steps[k].next * cells + next.state, steps[k].probability * next.probability});
        longer_to.push_back(to[k]);
        longer_to.back().push_back(next.state);
      }
    }
    steps = std::move(longer);
    to = std::move(longer_to);
  }
  for (size_t k = 0; k < steps.size() && game.swaps_collide(); ++k) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (from[i] != from[j] && to[k][i] == from[j] && to[k][j] == from[i]) {
          steps[k].next = kSink;
        }
      }
    }
  }
  return steps;
}

// Whether some sequence of steps of positive probability, none a swap,
// leads from each joint state to T (the complement is D', with the avoid set).
std::vector<bool> BruteForceCanReach(const MarkovGame& game) {
  const int states = game.num_joint_states();
  std::vector<bool> reaches(states, false);
  for (int s = 0; s < states; ++s) reaches[s] = game.IsTarget(s);
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < states; ++s) {
      if (reaches[s] || game.IsAvoid(s)) continue;
      for (int a = 0; a < game.num_joint_actions() && !reaches[s]; ++a) {
        for (const ExplicitStep& step : ExplicitSuccessors(game, s, a)) {
          if (step.next != kSink && reaches[step.next]) reaches[s] = changed = true;
        }
      }
    }
  }
  return reaches;
}

bool Absorbing(const MarkovGame& game, int s) { return game.IsTarget(s) || game.IsAvoid(s); }

// max_pi P(T before avoid or a swap) by plain value iteration on the explicit
// transitions, to a change below 1e-15.
double BruteForceMaxReach(const MarkovGame& game) {
  const int states = game.num_joint_states();
  std::vector<std::vector<std::vector<ExplicitStep>>> table(states);
  std::vector<double> value(states, 0.0);
  for (int s = 0; s < states; ++s) {
    if (game.IsTarget(s)) value[s] = 1.0;
    if (Absorbing(game, s)) continue;
    for (int a = 0; a < game.num_joint_actions(); ++a) {
      table[s].push_back(ExplicitSuccessors(game, s, a));
    }
  }
  for (double change = 1.0; change > 1e-15;) {
    change = 0.0;
    for (int s = 0; s < states; ++s) {
      double best = 0.0;
      for (const auto& steps : table[s]) {
        double q = 0.0;
        for (const ExplicitStep& step : steps) {
          if (step.next != kSink) q += step.probability * value[step.next];
        }
        best = std::max(best, q);
      }
      if (table[s].empty()) continue;
      change = std::max(change, std::abs(best - value[s]));
      value[s] = best;
    }
  }
  return value[game.initial_state()];
}

// v and the expected length (every step, plus the end action) of a policy,
// by one dense solve over the non-absorbing joint states.
struct ExactFigures {
  double reach = 0.0;
  double length = 0.0;
};

ExactFigures BruteForceEvaluate(const MarkovGame& game, const Policy& policy) {
  const int states = game.num_joint_states();
  const std::vector<bool> reaches = BruteForceCanReach(game);
  // T u D' end the episode (by the end action epsilon), as appendix B says.
  auto ends_in = [&](int s) { return game.IsTarget(s) || !reaches[s]; };
  std::vector<int> slot(states, -1);
  std::vector<int> open;
  for (int s = 0; s < states; ++s) {
    if (!ends_in(s)) {
      slot[s] = static_cast<int>(open.size());
      open.push_back(s);
    }
  }
  const int n = static_cast<int>(open.size());
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd reach = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd ends = Eigen::VectorXd::Zero(n);
  std::vector<double> row(game.num_joint_actions());
  for (int j = 0; j < n; ++j) {
    policy.DenseRow(open[j], row);
    for (int a = 0; a < game.num_joint_actions(); ++a) {
      if (row[a] == 0.0) continue;
      for (const ExplicitStep& step : ExplicitSuccessors(game, open[j], a)) {
        const double p = row[a] * step.probability;
        if (step.next == kSink || ends_in(step.next)) {
          ends[j] += p;
          if (step.next != kSink && game.IsTarget(step.next)) reach[j] += p;
        } else {
          system(j, slot[step.next]) -= p;
        }
      }
    }
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(system);
  const int start = slot[game.initial_state()];
  // Steps: (I - P) l = 1 + P(end); the end action is one more step.
  const Eigen::VectorXd length = lu.solve(Eigen::VectorXd::Ones(n) + ends);
  return {lu.solve(reach)[start], length[start]};
}

// A stochastic policy with a random row on every non-absorbing joint state.
Policy RandomPolicy(const MarkovGame& game, std::mt19937_64& rng) {
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  for (int s = 0; s < game.num_joint_states(); ++s) {
    if (Absorbing(game, s)) continue;
    double sum = 0.0;
    for (int a = 0; a < game.num_joint_actions(); ++a) {
      rows[s].push_back({a, weight(rng)});
      sum += rows[s].back().probability;
    }
    for (PolicyEntry& entry : rows[s]) entry.probability /= sum;
  }
  return Policy(game.num_joint_actions(), std::move(rows));
}

struct SmallGame {
  const char* name;
  GridMap map;
  std::vector<GridAgent> agents;
  double slip;
};

// Open maps where plans pass teammates: two robots around a pond, two
// crossing on two rows, three
// robots rotating on 2 x 3, four robots crossing the diagonals of 2 x 2 (a
// rotation of all four is no swap; an exchange of two is).
std::vector<SmallGame> SmallGames() {
  const auto open = [](int rows, int cols) {
    return GridMap{rows, cols, std::vector<Terrain>(rows * cols, Terrain::kFree)};
  };
  GridMap pond = open(3, 3);
  pond.terrain[4] = Terrain::kWater;
  return {
      {"two in a 3 x 3 ring around a pond", pond, {{{0, 0}, {2, 2}}, {{2, 2}, {0, 0}}}, 0.1},
      {"two crossing on 2 x 3", open(2, 3), {{{0, 0}, {0, 2}}, {{0, 2}, {0, 0}}}, 0.05},
      {"three on 2 x 3", open(2, 3), {{{0, 0}, {0, 2}}, {{0, 2}, {1, 0}}, {{1, 0}, {0, 0}}}, 0.1},
      {"four on 2 x 2",
       open(2, 2),
       {{{0, 0}, {1, 1}}, {{0, 1}, {1, 0}}, {{1, 0}, {0, 1}}, {{1, 1}, {0, 0}}},
       0.1}};
}

class SwapRule : public ::testing::TestWithParam<int> {
 protected:
  SmallGame small_ = SmallGames()[GetParam()];
  MarkovGame game_ =
      MakeGridGame(small_.map, small_.agents, small_.slip, CollisionRule::kSameCellOrSwap);
  ReachAvoidAnalysis analysis_ = AnalyzeReachAvoid(game_);
};

TEST_P(SwapRule, MaxReachAvoidEqualsBruteForce) {
  ASSERT_TRUE(game_.swaps_collide());
  const TransientTables tables = BuildTransientTables(game_, analysis_);
  const double exact = BruteForceMaxReach(game_);
  EXPECT_NEAR(SolveMaxReachAvoid(game_, analysis_, tables, {}).initial_value, exact, 1e-9)
      << small_.name;
  // The same map under the paper's rule lets agents pass through each other.
  const MarkovGame paper =
      MakeGridGame(small_.map, small_.agents, small_.slip, CollisionRule::kSameCell);
  const ReachAvoidAnalysis paper_analysis = AnalyzeReachAvoid(paper);
  const double same_cell =
      SolveMaxReachAvoid(paper, paper_analysis, BuildTransientTables(paper, paper_analysis), {})
          .initial_value;
  EXPECT_NEAR(same_cell, BruteForceMaxReach(paper), 1e-9) << small_.name;
  EXPECT_GE(same_cell, exact - 1e-12) << small_.name;
  // Where the robots' routes cross, swaps cost reach probability.
  if (GetParam() != 0) {
    EXPECT_GT(same_cell, exact + 1e-4) << small_.name;
  }
}

TEST_P(SwapRule, PolicyEvaluationEqualsBruteForce) {
  std::mt19937_64 rng(GetParam() + 11);
  const Policy policy = RandomPolicy(game_, rng);
  const ExactFigures exact = BruteForceEvaluate(game_, policy);
  const PolicyMetrics metrics = EvaluatePolicy(game_, analysis_, policy);
  EXPECT_NEAR(metrics.reach_avoid, exact.reach, 1e-9) << small_.name;
  EXPECT_NEAR(metrics.expected_length, exact.length, 1e-9 * exact.length) << small_.name;
  // The grid executor ends swapping episodes as collisions, so its success
  // estimates the same v.
  RolloutOptions options;
  options.episodes = 20000;
  options.seed = 3;
  const SuccessEstimate estimate =
      PolicyExecutor(game_, analysis_, policy).Estimate(CommunicationModel::Full(), options);
  EXPECT_NEAR(estimate.rate, exact.reach, testing::ThreeSigma(exact.reach, options.episodes));
  EXPECT_GT(estimate.swaps, 0) << small_.name;
}

// Occupancy: every episode ends once, in T, in D' or by a swap.
TEST_P(SwapRule, EveryEpisodeEndsOnce) {
  std::mt19937_64 rng(GetParam() + 21);
  const Policy policy = RandomPolicy(game_, rng);
  const OccupancyMeasure occupancy = ComputeOccupancy(game_, analysis_, RowsOf(policy));
  double ended = 0.0;
  for (int s : analysis_.absorbing) ended += occupancy.state_visits[s];
  double swapped = 0.0;
  for (double visits : occupancy.swap_end_visits) swapped += visits;
  EXPECT_GT(swapped, 1e-3) << small_.name;
  EXPECT_NEAR(ended + swapped, 1.0, 1e-9) << small_.name;
}

INSTANTIATE_TEST_SUITE_P(SmallGames, SwapRule, ::testing::Range(0, 4));

// Two agents in a 1 x 2 corridor that must exchange cells: under the rule no
// policy reaches the target, so the start is in D'.
TEST(SwapRule, CorridorExchangeIsADeadEnd) {
  GridMap map{1, 2, {Terrain::kFree, Terrain::kFree}};
  const MarkovGame game =
      MakeGridGame(map, {{{0, 0}, {0, 1}}, {{0, 1}, {0, 0}}}, 0.05, CollisionRule::kSameCellOrSwap);
  EXPECT_EQ(AnalyzeReachAvoid(game).state_class[game.initial_state()], StateClass::kDeadEnd);
}

}  // namespace
}  // namespace hush
