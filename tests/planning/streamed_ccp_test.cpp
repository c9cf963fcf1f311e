// The streamed CCP (CcpLayout::kStreamed, internal/streamed_ccp.h) against
// the dense one on games small enough for both: the same trace and the same
// pi_MD to 1e-9, from every start of the multi-start, under both collision
// rules; and the action classes it solves on.
#include "planning/internal/streamed_ccp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "abstraction/world_settings.h"
#include "planning/action_classes.h"
#include "planning/baseline.h"
#include "planning/multistart.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// Every figure of two traces within 1e-9 (relative to 1 or the figure).
void ExpectSameTrace(const MinDependencyResult& dense, const MinDependencyResult& streamed,
                     const std::string& what) {
  ASSERT_TRUE(dense.ok) << what << ": " << dense.failure;
  ASSERT_TRUE(streamed.ok) << what << ": " << streamed.failure;
  ASSERT_EQ(dense.trace.size(), streamed.trace.size()) << what;
  auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
  };
  for (size_t k = 0; k < dense.trace.size(); ++k) {
    const CcpIterate& d = dense.trace[k];
    const CcpIterate& s = streamed.trace[k];
    EXPECT_TRUE(near(d.objective, s.objective))
        << what << " " << k << ": " << d.objective << " " << s.objective;
    EXPECT_TRUE(near(d.total_correlation_bound, s.total_correlation_bound))
        << what << " " << k << ": " << d.total_correlation_bound << " "
        << s.total_correlation_bound;
    EXPECT_TRUE(near(d.reach_avoid, s.reach_avoid)) << what << " " << k;
    EXPECT_TRUE(near(d.expected_length, s.expected_length)) << what << " " << k;
    EXPECT_TRUE(near(d.length_multiplier, s.length_multiplier))
        << what << " " << k << ": " << d.length_multiplier << " " << s.length_multiplier;
    if (k > 0) {
      EXPECT_TRUE(near(d.subproblem_objective, s.subproblem_objective)) << what << " " << k;
    }
  }
  EXPECT_TRUE(near(dense.metrics.total_correlation_bound, streamed.metrics.total_correlation_bound))
      << what;
}

// The largest difference of two policies' probabilities over the transient states.
double PolicyDistance(const MarkovGame& game, const ReachAvoidAnalysis& analysis, const Policy& a,
                      const Policy& b) {
  std::vector<double> row_a(game.num_joint_actions()), row_b(game.num_joint_actions());
  double largest = 0.0;
  for (int s : analysis.transient) {
    a.DenseRow(s, row_a);
    b.DenseRow(s, row_b);
    for (size_t k = 0; k < row_a.size(); ++k)
      largest = std::max(largest, std::abs(row_a[k] - row_b[k]));
  }
  return largest;
}

class StreamedOnWorld : public ::testing::TestWithParam<const char*> {};

// The paper's single start: initial guess and 10 iterations.
TEST_P(StreamedOnWorld, SameTraceAndPolicyAsDense) {
  const WorldSpec world = LoadWorld(testing::WorldPath(GetParam()));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = CcpOptionsFromWorld(world, 0);
  options.iterations = 10;
  options.layout = CcpLayout::kDense;
  const MinDependencyResult dense =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  options.layout = CcpLayout::kStreamed;
  const MinDependencyResult streamed =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  ExpectSameTrace(dense, streamed, GetParam());
  ASSERT_TRUE(streamed.streamed != nullptr);
  EXPECT_TRUE(streamed.policy.empty());
  const Policy a = MinDependencyPolicy(problem.game, problem.analysis, dense);
  const Policy b = MinDependencyPolicy(problem.game, problem.analysis, streamed);
  EXPECT_LE(PolicyDistance(problem.game, problem.analysis, a, b), 1e-9);
  // The expanded policy is what the trace measured.
  const PolicyMetrics m = EvaluatePolicy(problem.game, problem.analysis, b);
  EXPECT_NEAR(m.total_correlation_bound, streamed.metrics.total_correlation_bound, 1e-9);
  EXPECT_NEAR(m.reach_avoid, streamed.metrics.reach_avoid, 1e-9);
  EXPECT_NEAR(m.expected_length, streamed.metrics.expected_length, 1e-9);
}

// Every start of the multi-start (baseline and random starts split their
// classes unevenly), 5 iterations each.
TEST_P(StreamedOnWorld, EveryMultiStartStartAsDense) {
  const WorldSpec world = LoadWorld(testing::WorldPath(GetParam()));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  CcpOptions options = CcpOptionsFromWorld(world, 0);
  options.iterations = 5;
  MultiStartOptions starts;
  starts.threads = 2;
  options.layout = CcpLayout::kDense;
  const MultiStartResult dense = SynthesizeMultiStart(
      problem.game, problem.analysis, tables, options, starts, &baseline, optimum.initial_value);
  options.layout = CcpLayout::kStreamed;
  const MultiStartResult streamed = SynthesizeMultiStart(
      problem.game, problem.analysis, tables, options, starts, &baseline, optimum.initial_value);
  ASSERT_EQ(dense.starts.size(), streamed.starts.size());
  for (size_t i = 0; i < dense.starts.size(); ++i) {
    ExpectSameTrace(dense.starts[i].result, streamed.starts[i].result,
                    std::string(GetParam()) + " " + dense.starts[i].name);
    const Policy a = MinDependencyPolicy(problem.game, problem.analysis, dense.starts[i].result);
    const Policy b = MinDependencyPolicy(problem.game, problem.analysis, streamed.starts[i].result);
    EXPECT_LE(PolicyDistance(problem.game, problem.analysis, a, b), 1e-9) << dense.starts[i].name;
  }
  EXPECT_EQ(dense.best, streamed.best);
}

// sum_j y_j g_j: a policy's objective in a program from its visits and its
// one-step gains there.
double Objective(const std::vector<double>& visits, const std::vector<double>& gains) {
  double sum = 0.0;
  for (size_t j = 0; j < visits.size(); ++j) sum += visits[j] * gains[j];
  return sum;
}

// A CCP step as the streamed solver makes it: the gains it reads off a
// solution's summaries give that solution's own objective, and the last
// policy's value under the next reward is a warm start that ends at the
// same optimum as the last value alone, in no more Newton steps.
TEST_P(StreamedOnWorld, WarmStartEvaluatesTheLastPolicyUnderTheNextReward) {
  const WorldSpec world = LoadWorld(testing::WorldPath(GetParam()));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const CcpOptions options = CcpOptionsFromWorld(world, 0);
  const double beta = options.correlation_weight;
  auto streamed = std::make_shared<const internal::StreamedGame>(problem.game, problem.analysis);
  std::vector<std::vector<double>> uniform(problem.game.num_agents());
  for (int i = 0; i < problem.game.num_agents(); ++i) {
    uniform[i].assign(streamed->local_start[i].back(), 1.0);
  }
  const auto first = internal::LinearizedStreamedReward(*streamed, uniform, options);
  internal::StreamedSoftSolver solver(streamed, options.soft);
  const internal::StreamedSolution a = solver.Solve(first, beta, 0.0, nullptr);
  ASSERT_EQ(a.status, SolveStatus::kConverged) << a.message;
  EXPECT_NEAR(
      Objective(a.visits, internal::SummarizedGains(*streamed, a, *first, first->step, beta, 1)),
      a.objective, 1e-10 * std::max(1.0, std::abs(a.objective)));

  const auto next = internal::LinearizedStreamedReward(
      *streamed, internal::LocalClassOccupancies(*streamed, a), options);
  const double a_under_next =
      Objective(a.visits, internal::SummarizedGains(*streamed, a, *next, next->step, beta, 1));
  const internal::StreamedSolution evaluated = solver.Solve(next, beta, 0.0, &a);
  ASSERT_EQ(evaluated.status, SolveStatus::kConverged) << evaluated.message;
  // The optimum of the next program is at least what the last policy earns there.
  EXPECT_LE(a_under_next, evaluated.objective + 1e-9);

  // The same program from the last value alone (a solver whose chain no
  // longer holds the last policy).
  internal::StreamedSoftSolver other(streamed, options.soft);
  internal::StreamedSolution value_only = other.Solve(first, beta, 0.0, nullptr);
  value_only.chain_stamp = 0;
  const internal::StreamedSolution plain = other.Solve(next, beta, 0.0, &value_only);
  ASSERT_EQ(plain.status, SolveStatus::kConverged) << plain.message;
  EXPECT_NEAR(evaluated.objective, plain.objective,
              1e-9 * std::max(1.0, std::abs(plain.objective)));
  EXPECT_LE(evaluated.iterations, plain.iterations);
}

// paper_two_agent: the paper's same-cell rule; long_valley: swaps collide.
INSTANTIATE_TEST_SUITE_P(SmallWorlds, StreamedOnWorld,
                         ::testing::Values("paper_two_agent", "long_valley", "paper_three_agent"));

// Random small games, three agents on 3 x 3 maps (walls everywhere), under
// both rules: one initial guess and 2 iterations.
TEST(StreamedCcp, RandomSmallGamesAsDense) {
  std::mt19937_64 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 60 && checked < 6; ++trial) {
    std::vector<int> free;
    const GridMap map = testing::RandomGridMap(rng, 3, 3, 6, free);
    if (free.size() < 6) continue;
    auto cell = [](int c) { return GridCell{c / 3, c % 3}; };
    const CollisionRule rule =
        checked % 2 == 0 ? CollisionRule::kSameCell : CollisionRule::kSameCellOrSwap;
    const MarkovGame game = MakeGridGame(map,
                                         {{cell(free[0]), cell(free[1])},
                                          {cell(free[2]), cell(free[3])},
                                          {cell(free[4]), cell(free[5])}},
                                         0.02 + 0.2 * (rng() % 100) / 100.0, rule);
    const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
    if (!analysis.IsTransient(game.initial_state())) continue;
    const TransientTables tables = BuildTransientTables(game, analysis);
    CcpOptions options;
    options.iterations = 2;
    options.layout = CcpLayout::kDense;
    const MinDependencyResult dense = SynthesizeMinDependency(game, analysis, tables, options);
    options.layout = CcpLayout::kStreamed;
    const MinDependencyResult streamed = SynthesizeMinDependency(game, analysis, tables, options);
    if (!dense.ok) continue;  // e.g. a start that cannot reach: both fail alike
    ExpectSameTrace(dense, streamed, "trial " + std::to_string(trial));
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// A robot in a corridor has 3 distinct actions (two moves and stay; the two
// moves into walls are one class), at a dead end 2, in the open 5.
TEST(ActionClasses, DuplicateMovesIntoWallsShareAClass) {
  const GridMap map{3,
                    3,
                    {Terrain::kMountain, Terrain::kFree, Terrain::kMountain,  //
                     Terrain::kFree, Terrain::kFree, Terrain::kFree,          //
                     Terrain::kMountain, Terrain::kMountain, Terrain::kMountain}};
  const MarkovGame game = MakeGridGame(map, {{{1, 0}, {1, 2}}}, 0.1, CollisionRule::kSameCell);
  const ActionClasses classes(game);
  EXPECT_TRUE(classes.merges());
  // (1, 0): right and stay valid, up, left and down are one class.
  EXPECT_EQ(classes.Count(0, 3), 3);
  EXPECT_EQ(classes.ClassOf(0, 3, kUp), classes.ClassOf(0, 3, kLeft));
  EXPECT_EQ(classes.ClassOf(0, 3, kUp), classes.ClassOf(0, 3, kDown));
  EXPECT_EQ(classes.Multiplicity(0, 3, classes.ClassOf(0, 3, kUp)), 3);
  // (1, 1): right, up, left, stay valid; down alone.
  EXPECT_EQ(classes.Count(0, 4), 5);
  // Without merging every action is a class.
  const ActionClasses identity(game, /*merge=*/false);
  EXPECT_FALSE(identity.merges());
  EXPECT_EQ(identity.Count(0, 3), 5);
}

}  // namespace
}  // namespace hush
