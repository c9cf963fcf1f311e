#include "planning/multistart.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "abstraction/world_settings.h"
#include "planning/baseline.h"
#include "tests/fixture.h"

namespace hush {
namespace {

CcpOptions OptionsFor(const WorldSpec& world) { return CcpOptionsFromWorld(world, 0); }

// long_valley: the paper's single start lands in the fail-fast optimum.
TEST(MultiStart, EscapesTheFailFastOptimum) {
  const WorldSpec world = LoadWorld(testing::WorldPath("long_valley"));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const CcpOptions options = OptionsFor(world);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);

  const MinDependencyResult single =
      SynthesizeMinDependency(problem.game, problem.analysis, tables, options);
  ASSERT_TRUE(single.ok);
  EXPECT_LT(single.metrics.reach_avoid, 0.05);

  const MultiStartResult multi = SynthesizeMultiStart(
      problem.game, problem.analysis, tables, options, {}, &baseline, optimum.initial_value);
  ASSERT_GE(multi.best, 0);
  ASSERT_EQ(multi.starts.size(), 5u);
  const StartOutcome& best = multi.starts[multi.best];
  // Swaps collide on long_valley: the best pi_MD goes around the block
  // (v_full 0.919 against the baseline's 0.998).
  EXPECT_GE(best.result.metrics.reach_avoid, 0.9);
  EXPECT_GT(best.objective, single.trace.back().objective + 0.1);
  // The entropy start of the multi-start run is the single run.
  EXPECT_EQ(multi.starts[0].name, "entropy");
  EXPECT_DOUBLE_EQ(multi.starts[0].objective, single.trace.back().objective);
  // The user is told, in words.
  ASSERT_EQ(multi.warnings.size(), 1u);
  EXPECT_NE(multi.warnings[0].find("local optima"), std::string::npos);
  EXPECT_NE(multi.warnings[0].find("--min-reach"), std::string::npos);
  for (const StartOutcome& s : multi.starts) EXPECT_LE(s.objective, best.objective);
}

TEST(MultiStart, WarnsWhenTheBestStillFailsFast) {
  MultiStartResult result;
  StartOutcome only;
  only.name = "entropy";
  only.objective = -0.4;
  only.result.ok = true;
  only.result.metrics.reach_avoid = 0.2;
  result.starts.push_back(only);
  result.best = 0;
  const auto warnings = MultiStartWarnings(result, 0.99);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("less than half"), std::string::npos);
  // One start: more starts come first in the advice.
  EXPECT_NE(warnings[0].find("--starts"), std::string::npos);
  // The best of several: the weight is what to change, not the starts.
  StartOutcome other = only;
  other.name = "reach";
  other.objective = -0.5;
  result.starts.push_back(other);
  const auto of_several = MultiStartWarnings(result, 0.99);
  ASSERT_EQ(of_several.size(), 1u);
  EXPECT_NE(of_several[0].find("Lower the correlation weight"), std::string::npos) << of_several[0];
  EXPECT_EQ(of_several[0].find("--starts"), std::string::npos) << of_several[0];
  result.starts.pop_back();
  result.starts[0].result.metrics.reach_avoid = 0.9;
  EXPECT_TRUE(MultiStartWarnings(result, 0.99).empty());
}

// The single-start path (the paper's procedure alone) is warned too: on
// long_valley it fails fast, on paper_two_agent it does not.
TEST(SynthesisWarnings, SingleStartThatFailsFastIsWarned) {
  for (const bool fails_fast : {true, false}) {
    const WorldSpec world =
        LoadWorld(testing::WorldPath(fails_fast ? "long_valley" : "paper_two_agent"));
    const GridAbstraction problem = BuildGridAbstraction(world);
    const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
    const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
    const MinDependencyResult single =
        SynthesizeMinDependency(problem.game, problem.analysis, tables, OptionsFor(world));
    ASSERT_TRUE(single.ok) << world.name;
    ASSERT_EQ(single.metrics.reach_avoid < 0.5 * optimum.initial_value, fails_fast) << world.name;
    const auto warnings = SynthesisWarnings(single, optimum.initial_value);
    if (fails_fast) {
      ASSERT_EQ(warnings.size(), 1u);
      EXPECT_NE(warnings[0].find("less than half"), std::string::npos) << warnings[0];
    } else {
      EXPECT_TRUE(warnings.empty()) << warnings[0];
    }
  }
}

TEST(SynthesisWarnings, FailedRunIsWarned) {
  MinDependencyResult failed;
  failed.failure = "subproblem 3: ipopt status -2";
  const auto warnings = SynthesisWarnings(failed, 0.99);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(failed.failure), std::string::npos) << warnings[0];
}

// With one agent C-bar is 0, so the objective v - delta l is maximized by
// value iteration exactly; on random single-agent grids multi-start finds it.
TEST(MultiStart, FindsTheKnownOptimumOfSingleAgentGames) {
  std::mt19937_64 rng(17);
  int checked = 0;
  for (int trial = 0; trial < 30 && checked < 4; ++trial) {
    std::vector<int> free;
    const GridMap map = testing::RandomGridMap(rng, 4, 4, 8, free);
    if (free.size() < 2) continue;
    const MarkovGame game =
        MakeGridGame(map, {{{free[0] / 4, free[0] % 4}, {free[1] / 4, free[1] % 4}}}, 0.1,
                     CollisionRule::kSameCell);
    const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
    if (!analysis.IsTransient(game.initial_state())) continue;
    const TransientTables tables = BuildTransientTables(game, analysis);
    CcpOptions options;
    options.length_weight = 0.02;
    // Exact optimum of v - delta l by value iteration on r = P(T) - delta * step_length.
    std::vector<double> value(analysis.transient.size(), 0.0);
    const int actions = game.num_joint_actions();
    for (int sweep = 0; sweep < 20000; ++sweep) {
      double change = 0.0;
      for (size_t j = 0; j < analysis.transient.size(); ++j) {
        int locals[1];
        game.DecodeState(analysis.transient[j], locals);
        double best = -1e300;
        for (int a = 0; a < actions; ++a) {
          double q = tables.target_probability[j * actions + a] -
                     options.length_weight * tables.step_length[j * actions + a];
          for (const Successor& next : game.agent(0).Successors(locals[0], a)) {
            const int slot = analysis.transient_slot[next.state];
            if (slot >= 0) q += next.probability * value[slot];
          }
          best = std::max(best, q);
        }
        change = std::max(change, std::abs(best - value[j]));
        value[j] = best;
      }
      if (change < 1e-14) break;
    }
    const double exact = value[analysis.transient_slot[game.initial_state()]];
    const MultiStartResult multi =
        SynthesizeMultiStart(game, analysis, tables, options, {}, nullptr, 1.0);
    ASSERT_GE(multi.best, 0);
    EXPECT_NEAR(multi.starts[multi.best].objective, exact, 1e-3) << "trial " << trial;
    EXPECT_LE(multi.starts[multi.best].objective, exact + 1e-9) << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Deterministic moves (slip 0): a greedy policy's ties can cycle and soft
// policies can underflow to cycles; every start must still end finite.
TEST(MultiStart, DeterministicMovesEveryStartEndsFinite) {
  WorldSpec world = LoadWorld(testing::WorldPath("paper_two_agent"));
  world.grid.slip = 0.0;
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  const MultiStartResult multi =
      SynthesizeMultiStart(problem.game, problem.analysis, tables, OptionsFor(world), {}, &baseline,
                           optimum.initial_value);
  ASSERT_EQ(multi.starts.size(), 5u);
  for (const StartOutcome& s : multi.starts) {
    EXPECT_TRUE(s.result.ok) << s.name << ": " << s.result.failure;
    EXPECT_TRUE(std::isfinite(s.objective)) << s.name;
  }
  ASSERT_GE(multi.best, 0);
  EXPECT_GE(multi.starts[multi.best].result.metrics.reach_avoid, 0.95);
}

TEST(MultiStart, SameAnswerWhateverTheThreadCount) {
  const WorldSpec world = LoadWorld(testing::WorldPath("paper_two_agent"));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = OptionsFor(world);
  options.iterations = 10;
  MultiStartOptions starts;
  std::vector<double> objectives;
  for (int threads : {1, 2}) {
    starts.threads = threads;
    const MultiStartResult r =
        SynthesizeMultiStart(problem.game, problem.analysis, tables, options, starts, nullptr, 1.0);
    for (const StartOutcome& s : r.starts) objectives.push_back(s.objective);
  }
  const size_t half = objectives.size() / 2;
  for (size_t k = 0; k < half; ++k) EXPECT_EQ(objectives[k], objectives[k + half]);
}

// Ipopt's sequential MUMPS is not thread-safe; starts on two threads used to
// crash within a second. They must complete and agree with one thread.
TEST(MultiStart, IpoptStartsOnTwoThreadsAgreeWithOne) {
  const GridMap map{3, 3, std::vector<Terrain>(9, Terrain::kFree)};
  const MarkovGame game =
      MakeGridGame(map, {{{0, 0}, {2, 2}}, {{2, 2}, {0, 0}}}, 0.05, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  const TransientTables tables = BuildTransientTables(game, analysis);
  CcpOptions options;
  options.solver = SubproblemSolver::kIpopt;
  options.iterations = 2;
  MultiStartOptions starts;
  starts.random_starts = 3;
  std::vector<MultiStartResult> runs;
  for (int threads : {1, 2}) {
    starts.threads = threads;
    runs.push_back(SynthesizeMultiStart(game, analysis, tables, options, starts, nullptr, 1.0));
  }
  ASSERT_EQ(runs[0].starts.size(), 5u);
  ASSERT_EQ(runs[1].starts.size(), runs[0].starts.size());
  EXPECT_EQ(runs[1].best, runs[0].best);
  for (size_t k = 0; k < runs[0].starts.size(); ++k) {
    const MinDependencyResult& one = runs[0].starts[k].result;
    const MinDependencyResult& two = runs[1].starts[k].result;
    ASSERT_TRUE(one.ok) << runs[0].starts[k].name << ": " << one.failure;
    EXPECT_EQ(two.policy, one.policy) << runs[0].starts[k].name;
    EXPECT_EQ(runs[1].starts[k].objective, runs[0].starts[k].objective);
  }
}

}  // namespace
}  // namespace hush
