#include "planning/occupancy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planning/baseline.h"
#include "planning/policy.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// Two agents on a deterministic 3-state chain 0 -> 1 -> 2 with two actions
// that both move forward; target: both at 2. They advance in lockstep, so the
// joint path is (0,0) (1,1) (2,2) whatever the policy.
MarkovGame LockstepGame() {
  std::vector<std::vector<Successor>> rows = {{{1, 1.0}}, {{1, 1.0}}, {{2, 1.0}},
                                              {{2, 1.0}}, {{2, 1.0}}, {{2, 1.0}}};
  LocalMdp chain(3, 2, rows);
  std::vector<std::uint8_t> target(9, 0);
  target[2 * 3 + 2] = 1;
  return MarkovGame({chain, chain}, {0, 0}, target, std::vector<AvoidCause>(9, AvoidCause::kNone));
}

TEST(TotalCorrelation, ZeroForAProductPolicy) {
  const MarkovGame game = LockstepGame();
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  ASSERT_EQ(analysis.transient.size(), 2u);
  // Each agent picks its action uniformly and independently.
  const Policy product = UniformPolicy(game, analysis.transient);
  const PolicyMetrics m = EvaluatePolicy(game, analysis, product);
  EXPECT_NEAR(m.total_correlation_bound, 0.0, 1e-12);
  EXPECT_NEAR(m.reach_avoid, 1.0, 1e-12);
  EXPECT_NEAR(m.expected_length, 3.0, 1e-12);
}

TEST(TotalCorrelation, MatchesHandComputationForCoordinatedPolicy) {
  const MarkovGame game = LockstepGame();
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  // Both agents take the same action, each of the two with probability 1/2:
  // per step the joint entropy is log 2 and each local entropy is log 2, so
  // over two steps C-bar = 2 * (2 log 2) - 2 log 2 = 2 log 2.
  std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
  for (int s : analysis.transient) rows[s] = {{0, 0.5}, {3, 0.5}};
  const Policy coordinated(game.num_joint_actions(), rows);
  const PolicyMetrics m = EvaluatePolicy(game, analysis, coordinated);
  EXPECT_NEAR(m.total_correlation_bound, 2.0 * std::log(2.0), 1e-12);
  // A deterministic joint policy has no correlation either.
  for (int s : analysis.transient) rows[s] = {{1, 1.0}};
  EXPECT_NEAR(EvaluatePolicy(game, analysis, Policy(game.num_joint_actions(), rows))
                  .total_correlation_bound,
              0.0, 1e-12);
}

TEST(TotalCorrelation, EndStateCountsTerminationInformation) {
  // One agent's goal is reached at a time that the other agent's local state
  // does not reveal: the end action makes C-bar positive even for a product
  // policy. Two independent coins: agent i moves 0 -> 1 with probability 1/2
  // per step; target: both at 1.
  std::vector<std::vector<Successor>> rows = {{{0, 0.5}, {1, 0.5}}, {{1, 1.0}}};
  LocalMdp coin(2, 1, rows);
  std::vector<std::uint8_t> target(4, 0);
  target[3] = 1;
  const MarkovGame game({coin, coin}, {0, 0}, target,
                        std::vector<AvoidCause>(4, AvoidCause::kNone));
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  const Policy only = UniformPolicy(game, analysis.transient);
  const PolicyMetrics m = EvaluatePolicy(game, analysis, only);
  // Visits: y(0,0) = 4/3, y(0,1) = y(1,0) = 2/3 (each), target reached once.
  // Agent 0 at local 1: 2/3 visits acting, 1 visit ending -> binary entropy
  // of (2/5, 3/5) times 5/3; local 0 never ends. Same for agent 1.
  const double h = -(0.4 * std::log(0.4) + 0.6 * std::log(0.6));
  EXPECT_NEAR(m.total_correlation_bound, 2.0 * (5.0 / 3.0) * h, 1e-12);
  EXPECT_NEAR(m.expected_length, 4.0 / 3.0 + 4.0 / 3.0 + 1.0, 1e-12);
}

TEST(ReferencePolicies, ReproducePaperCorrelationAndReach) {
  struct Case {
    const char* world;
    double reach;
    double correlation;
  };
  for (const Case& c :
       {Case{"paper_two_agent", 0.998637, 13.99}, Case{"paper_three_agent", 0.991317, 26.20}}) {
    const GridAbstraction problem = testing::LoadAbstraction(c.world);
    const Policy policy = ReadPolicyCsv(testing::ReferencePolicy(c.world), problem.game);
    const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, policy);
    EXPECT_NEAR(m.reach_avoid, c.reach, 1e-6) << c.world;
    EXPECT_NEAR(m.total_correlation_bound, c.correlation, 0.005) << c.world;
  }
}

// A policy that stays put in every state of the slip-0 two-agent world.
Policy StayEverywhere(const GridAbstraction& problem) {
  const int stay = problem.game.num_joint_actions() - 1;  // every agent's kStay
  std::vector<std::vector<PolicyEntry>> rows(problem.game.num_joint_states());
  for (int s : problem.analysis.transient) rows[s] = {{stay, 1.0}};
  return Policy(problem.game.num_joint_actions(), std::move(rows));
}

// With deterministic moves a policy can cycle for ever (a CSV can hold one):
// its occupancy measure is infinite, so evaluating it is a clear error.
TEST(ImproperPolicy, EvaluationSaysThePolicyNeverEnds) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent", 0.0);
  const Policy stay = StayEverywhere(problem);
  EXPECT_EQ(NeverEndingState(problem.game, problem.analysis, RowsOf(stay)),
            problem.game.initial_state());
  try {
    EvaluatePolicy(problem.game, problem.analysis, stay);
    ADD_FAILURE() << "an improper policy was evaluated";
  } catch (const ImproperPolicyError& e) {
    EXPECT_EQ(e.joint_state(), problem.game.initial_state());
    EXPECT_NE(std::string(e.what()).find("never ends"), std::string::npos) << e.what();
  }
}

// A policy that cycles only in states it never visits is proper: its figures
// are those of the states it visits (the chain of all transient states is
// singular, the one it visits is not).
TEST(ImproperPolicy, CyclesOutsideThePolicysReachDoNotMatter) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent", 0.0);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy greedy = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  const OccupancyMeasure visits = ComputeOccupancy(problem.game, problem.analysis, RowsOf(greedy));
  const Policy stay = StayEverywhere(problem);
  std::vector<std::vector<PolicyEntry>> rows(problem.game.num_joint_states());
  int unvisited = 0;
  for (int s : problem.analysis.transient) {
    const PolicyRow row = visits.state_visits[s] > 0.0 ? greedy.Row(s) : stay.Row(s);
    rows[s].assign(row.begin(), row.end());
    unvisited += visits.state_visits[s] > 0.0 ? 0 : 1;
  }
  ASSERT_GT(unvisited, 0);
  const Policy mixed(problem.game.num_joint_actions(), std::move(rows));
  EXPECT_EQ(NeverEndingState(problem.game, problem.analysis, RowsOf(mixed)), -1);
  const PolicyMetrics expected = EvaluatePolicy(problem.game, problem.analysis, greedy);
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, mixed);
  EXPECT_NEAR(m.reach_avoid, expected.reach_avoid, 1e-12);
  EXPECT_NEAR(m.expected_length, expected.expected_length, 1e-9);
  EXPECT_NEAR(m.total_correlation_bound, expected.total_correlation_bound, 1e-9);
}

TEST(PolicyCsv, RoundTripsAndRejectsBadRows) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  testing::TempDir dir;
  const Policy uniform = UniformPolicy(problem.game, problem.analysis.transient);
  WritePolicyCsv(uniform, problem.game, dir.path() / "p.csv");
  const Policy back = ReadPolicyCsv(dir.path() / "p.csv", problem.game);
  for (int s : problem.analysis.transient) {
    ASSERT_EQ(back.Row(s).size(), 25u);
    EXPECT_DOUBLE_EQ(back.Row(s)[3].probability, 0.04);
  }
  auto bad = [&](const std::string& text, const std::string& where) {
    const auto path = dir.Write("bad.csv", text);
    try {
      ReadPolicyCsv(path, problem.game);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  };
  bad("state,action,probability\n0,0,0.5\n0,1,0.2\n", "bad.csv:2: probabilities of state 0");
  bad("state,action,probability\n0,99,1\n", "bad.csv:2: action 99");
  bad("state,action,probability\n700,0,1\n", "bad.csv:2: state 700");
  bad("state,action,probability\n0,0,x\n", "bad.csv:2: probability is not a number");
  bad("state,action,probability\n0,0,1\n0,0,1\n", "bad.csv:3: duplicate");
}

}  // namespace
}  // namespace hush
