#include "planning/ccp.h"

#include <gtest/gtest.h>

#include <random>

#include "abstraction/world_settings.h"
#include "planning/baseline.h"
#include "planning/execution.h"
#include "tests/fixture.h"

namespace hush {
namespace {

CcpOptions OptionsFor(const WorldSpec& world) { return CcpOptionsFromWorld(world, 0); }

struct Synthesized {
  GridAbstraction problem;
  MinDependencyResult result;
  Policy policy;
};

Synthesized Synthesize(const std::string& name) {
  const WorldSpec world = LoadWorld(testing::WorldPath(name));
  GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  MinDependencyResult result =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, OptionsFor(world));
  Policy policy = PolicyFromDense(problem.game, problem.analysis, result.policy);
  return {std::move(problem), std::move(result), std::move(policy)};
}

double Success(const Synthesized& s, const CommunicationModel& comm, BelievedEnd behaviour,
               long long episodes) {
  const PolicyExecutor executor(s.problem.game, s.problem.analysis, s.policy);
  RolloutOptions options;
  options.episodes = episodes;
  options.seed = 5;
  options.believed_end = behaviour;
  return executor.Estimate(comm, options).rate;
}

TEST(MinDependency, TwoAgentPaperWorld) {
  const Synthesized s = Synthesize("paper_two_agent");
  ASSERT_TRUE(s.result.ok) << s.result.failure;
  ASSERT_EQ(s.result.trace.size(), 101u);
  EXPECT_LE(s.result.metrics.total_correlation_bound, 3.5);
  EXPECT_GE(s.result.metrics.reach_avoid, 0.95);
  const long long n = 6000;
  const double none = Success(s, CommunicationModel::Never(), BelievedEnd::kUniform, n);
  EXPECT_GE(none, 0.93);
  EXPECT_GE(Success(s, CommunicationModel::Full(), BelievedEnd::kUniform, n), 0.95);
  // The CCP never makes the objective worse (up to solver tolerance).
  for (size_t k = 1; k < s.result.trace.size(); ++k) {
    EXPECT_GE(s.result.trace[k].objective, s.result.trace[k - 1].objective - 1e-8) << k;
  }
}

TEST(MinDependency, ThreeAgentPaperWorld) {
  const Synthesized s = Synthesize("paper_three_agent");
  ASSERT_TRUE(s.result.ok) << s.result.failure;
  EXPECT_LE(s.result.metrics.total_correlation_bound, 4.0);
  EXPECT_GE(s.result.metrics.reach_avoid, 0.80);
  const long long n = 6000;
  EXPECT_GE(Success(s, CommunicationModel::Full(), BelievedEnd::kUniform, n), 0.80);
  EXPECT_GE(Success(s, CommunicationModel::Never(), BelievedEnd::kUniform, n), 0.65);
  EXPECT_GE(Success(s, CommunicationModel::Never(), BelievedEnd::kResample, n), 0.80);
}

// The soft backups and chain fills split their states across threads (on
// this world at any thread count above one): the CCP must not notice.
TEST(MinDependency, SameResultWhateverTheThreadCount) {
  const WorldSpec world = LoadWorld(testing::WorldPath("paper_three_agent_5x5"));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  std::vector<MinDependencyResult> runs;
  for (int threads : {1, 2, 3}) {
    CcpOptions options = CcpOptionsFromWorld(world, threads);
    options.iterations = 1;
    runs.push_back(SynthesizeMinDependency(problem.game, problem.analysis, tables, options));
  }
  ASSERT_TRUE(runs[0].ok) << runs[0].failure;
  for (size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].policy, runs[0].policy) << k;
    EXPECT_EQ(runs[k].visits, runs[0].visits) << k;
    ASSERT_EQ(runs[k].trace.size(), runs[0].trace.size());
    for (size_t i = 0; i < runs[0].trace.size(); ++i) {
      EXPECT_EQ(runs[k].trace[i].objective, runs[0].trace[i].objective) << k << " " << i;
    }
  }
}

// The cap binds in the initial guess and in no CCP subproblem, on every
// shipped world (the four-agent one takes about half a minute).
class LengthCapOnWorld : public ::testing::TestWithParam<const char*> {};

TEST_P(LengthCapOnWorld, BindsInTheInitialGuessOnly) {
  const char* name = GetParam();
  const WorldSpec world = LoadWorld(testing::WorldPath(name));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = OptionsFor(world);
  options.iterations = 3;
  options.max_length = 100.0;  // the public reference code's cap on every subproblem
  const MinDependencyResult r =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  ASSERT_TRUE(r.ok) << r.failure;
  // Initial guess: max v - 0.1 l + 0.1 H is unbounded without l <= 20.
  EXPECT_GT(r.trace[0].length_multiplier, 0.0) << name;
  EXPECT_NEAR(r.trace[0].expected_length, 20.0, 1e-7) << name;
  for (size_t k = 1; k < r.trace.size(); ++k) {
    EXPECT_EQ(r.trace[k].length_multiplier, 0.0) << name;
    EXPECT_LT(r.trace[k].expected_length, 100.0) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedWorlds, LengthCapOnWorld,
                         ::testing::Values("paper_two_agent", "paper_three_agent", "long_valley"));
// The scale worlds (ctest label `scale`: minutes on 2 cores).
INSTANTIATE_TEST_SUITE_P(ScaleWorlds, LengthCapOnWorld,
                         ::testing::Values("paper_three_agent_5x5", "four_agent_4x4"));

// The fast and Ipopt paths on the same programs, on the two-agent worlds (the
// three-agent ones take Ipopt minutes per subproblem).
class SolversAgreeOnWorld : public ::testing::TestWithParam<const char*> {};

// Each solver runs its own CCP: the C-bar traces agree over 10 iterations.
TEST_P(SolversAgreeOnWorld, CcpTraceOverTenIterations) {
  const WorldSpec world = LoadWorld(testing::WorldPath(GetParam()));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = OptionsFor(world);
  options.iterations = 10;
  const MinDependencyResult fast =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  options.solver = SubproblemSolver::kIpopt;
  const MinDependencyResult ipopt =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  ASSERT_TRUE(fast.ok) << fast.failure;
  ASSERT_TRUE(ipopt.ok) << ipopt.failure;
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(fast.trace[k].total_correlation_bound, ipopt.trace[k].total_correlation_bound, 1e-4)
        << "iteration " << k;
  }
}

// Both solvers on the very same subproblems (those of the fast CCP's first 10
// iterations, and the initial guess): objectives agree to 1e-6 relative.
TEST_P(SolversAgreeOnWorld, SameSubproblemSameObjective) {
  const WorldSpec world = LoadWorld(testing::WorldPath(GetParam()));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = OptionsFor(world);
  CcpOptions reference = options;
  reference.solver = SubproblemSolver::kIpopt;
  ProgramSolution current = SolveInitialGuess(problem.game, problem.analysis, tables, options);
  const ProgramSolution guess =
      SolveInitialGuess(problem.game, problem.analysis, tables, reference);
  ASSERT_EQ(current.status, SolveStatus::kConverged);
  ASSERT_EQ(guess.status, SolveStatus::kConverged) << guess.message;
  EXPECT_NEAR(current.objective, guess.objective, 1e-6 * std::abs(guess.objective));
  for (int k = 1; k <= 10; ++k) {
    const std::vector<double> reward = LinearizedReward(problem.game, problem.analysis, tables,
                                                        current.policy, current.visits, options);
    ProgramSolution fast = SolveCappedProgram(problem.game, problem.analysis, tables, reward,
                                              options.correlation_weight, std::nullopt,
                                              SubproblemSolver::kFast, &current, options, nullptr);
    const ProgramSolution ipopt = SolveCappedProgram(
        problem.game, problem.analysis, tables, reward, options.correlation_weight, std::nullopt,
        SubproblemSolver::kIpopt, &current, reference, nullptr);
    ASSERT_EQ(fast.status, SolveStatus::kConverged);
    ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.message;
    EXPECT_NEAR(fast.objective, ipopt.objective, 1e-6 * std::abs(ipopt.objective))
        << "iteration " << k;
    current = std::move(fast);
  }
}

INSTANTIATE_TEST_SUITE_P(TwoAgentWorlds, SolversAgreeOnWorld,
                         ::testing::Values("paper_two_agent", "long_valley"));

// Random small games: two agents on random 3x3 maps, one CCP subproblem,
// under the paper's rule and with swaps as collisions.
class SolversAgreeUnderRule : public ::testing::TestWithParam<CollisionRule> {};

TEST_P(SolversAgreeUnderRule, SubproblemOnRandomSmallGames) {
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int trial = 0; trial < 40 && checked < 5; ++trial) {
    std::vector<int> free;
    const GridMap map = testing::RandomGridMap(rng, 3, 3, 10, free);
    if (free.size() < 4) continue;
    auto cell = [](int c) { return GridCell{c / 3, c % 3}; };
    const MarkovGame game =
        MakeGridGame(map, {{cell(free[0]), cell(free[1])}, {cell(free[2]), cell(free[3])}},
                     0.02 + 0.2 * (rng() % 100) / 100.0, GetParam());
    const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
    if (!analysis.IsTransient(game.initial_state())) continue;
    const TransientTables tables = BuildTransientTables(game, analysis);
    CcpOptions options;
    options.iterations = 1;
    const MinDependencyResult fast = SynthesizeMinDependency(game, analysis, tables, options);
    options.solver = SubproblemSolver::kIpopt;
    const MinDependencyResult ipopt = SynthesizeMinDependency(game, analysis, tables, options);
    ASSERT_TRUE(fast.ok && ipopt.ok) << fast.failure << ipopt.failure;
    for (int k = 0; k <= 1; ++k) {
      EXPECT_NEAR(fast.trace[k].subproblem_objective, ipopt.trace[k].subproblem_objective,
                  1e-6 * std::max(1e-3, std::abs(ipopt.trace[k].subproblem_objective)))
          << "trial " << trial << " iteration " << k;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

INSTANTIATE_TEST_SUITE_P(Rules, SolversAgreeUnderRule,
                         ::testing::Values(CollisionRule::kSameCell,
                                           CollisionRule::kSameCellOrSwap));

}  // namespace
}  // namespace hush
