#include "planning/baseline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planning/occupancy.h"
#include "planning/transition_kernel.h"
#include "tests/fixture.h"

namespace hush {
namespace {

struct Case {
  const char* world;
  double optimum;
};

class BaselineTest : public ::testing::TestWithParam<Case> {};

TEST_P(BaselineTest, GreedyReachesTheExactOptimum) {
  const GridAbstraction problem = testing::LoadAbstraction(GetParam().world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  EXPECT_NEAR(optimum.initial_value, GetParam().optimum, 1e-6);
  const Policy greedy = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, greedy);
  EXPECT_NEAR(m.reach_avoid, optimum.initial_value, 1e-10);
  // Deterministic: one action per transient state.
  for (int s : problem.analysis.transient) ASSERT_EQ(greedy.Row(s).size(), 1u);
}

// The LP through Ipopt at tol 1e-13 takes seconds on the two-agent world and
// many minutes on the three-agent one (63k variables, 7.8M Jacobian entries),
// so it is checked on the two-agent world.
TEST(LpBaseline, AgreesWithValueIterationOnTheTwoAgentWorld) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  IpoptOptions options;
  options.tolerance = 1e-13;
  const LpBaseline lp = SolveLpBaseline(problem.game, problem.analysis, tables, options);
  ASSERT_EQ(lp.solution.status, SolveStatus::kConverged) << lp.solution.message;
  EXPECT_NEAR(lp.solution.objective, optimum.initial_value, 1e-8);
  // The LP policy itself, evaluated exactly, attains it too.
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, lp.policy);
  EXPECT_NEAR(m.reach_avoid, optimum.initial_value, 1e-8);
}

// q(s, a) of every joint action at transient state s from the optimal values.
std::vector<double> ActionValuesAt(const GridAbstraction& problem, const TransientTables& tables,
                                   const MaxReachAvoid& optimum, int s) {
  const int actions = problem.game.num_joint_actions();
  TransitionKernel kernel(problem.game);
  kernel.Bind(s);
  std::vector<double> next(kernel.num_successors());
  for (int k = 0; k < kernel.num_successors(); ++k) {
    const int slot = problem.analysis.transient_slot[kernel.successors()[k]];
    next[k] = slot >= 0 ? optimum.value[slot] : 0.0;
  }
  std::vector<double> q(actions);
  kernel.PullBack(next, q);
  const long long j = problem.analysis.transient_slot[s];
  for (int a = 0; a < actions; ++a) q[a] += tables.target_probability[j * actions + a];
  return q;
}

// The tie rule changes pi_base only where the plain lowest-index argmax
// never reaches T; on the paper's worlds (slip 0.05: every policy is proper)
// pi_base is the plain argmax, state by state.
TEST_P(BaselineTest, PaperWorldsKeepThePlainArgmax) {
  const GridAbstraction problem = testing::LoadAbstraction(GetParam().world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy greedy = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  for (int s : problem.analysis.transient) {
    const std::vector<double> q = ActionValuesAt(problem, tables, optimum, s);
    const double best = *std::max_element(q.begin(), q.end());
    const auto plain =
        std::find_if(q.begin(), q.end(), [&](double v) { return v >= best - 1e-12; });
    ASSERT_EQ(greedy.Row(s)[0].action, plain - q.begin()) << "state " << s;
  }
}

// With deterministic moves many joint actions tie at value 1 and the lowest
// index among them can cycle for ever; pi_base must still end and reach.
TEST(GreedyBaseline, DeterministicMovesGiveAProperPolicyThatReaches) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent", 0.0);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  EXPECT_DOUBLE_EQ(optimum.initial_value, 1.0);
  const Policy greedy = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  EXPECT_EQ(NeverEndingState(problem.game, problem.analysis, RowsOf(greedy)), -1);
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, greedy);
  EXPECT_NEAR(m.reach_avoid, 1.0, 1e-12);
  // Each agent is 4 moves from its goal; detours around the other cost a few.
  EXPECT_TRUE(std::isfinite(m.expected_length));
  EXPECT_LE(m.expected_length, 30.0);
  for (int s : problem.analysis.transient) ASSERT_EQ(greedy.Row(s).size(), 1u);
}

// Near-deterministic moves: value iteration stops in few sweeps, at the value.
TEST(SolveMaxReachAvoid, NearlyDeterministicMovesConvergeInFewSweeps) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent", 1e-6);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  EXPECT_LE(optimum.sweeps, 200) << optimum.sweeps;
  const Policy greedy = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, greedy);
  EXPECT_NEAR(m.reach_avoid, optimum.initial_value, 1e-12);
  EXPECT_GT(optimum.initial_value, 0.99999);
}

INSTANTIATE_TEST_SUITE_P(PaperWorlds, BaselineTest,
                         ::testing::Values(Case{"paper_two_agent", 0.998639},
                                           Case{"paper_three_agent", 0.991319}));

}  // namespace
}  // namespace hush
