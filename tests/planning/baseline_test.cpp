#include "planning/baseline.h"

#include <gtest/gtest.h>

#include "planning/occupancy.h"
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

INSTANTIATE_TEST_SUITE_P(PaperWorlds, BaselineTest,
                         ::testing::Values(Case{"paper_two_agent", 0.998639},
                                           Case{"paper_three_agent", 0.991319}));

}  // namespace
}  // namespace hush
