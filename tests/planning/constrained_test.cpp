#include "planning/constrained.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "abstraction/world_settings.h"
#include "planning/baseline.h"
#include "tests/fixture.h"

namespace hush {
namespace {

struct WorldSetup {
  GridAbstraction problem;
  TransientTables tables;
  CcpOptions options;
  MaxReachAvoid optimum;
  Policy baseline;
};

WorldSetup Load(const std::string& name) {
  const WorldSpec world = LoadWorld(testing::WorldPath(name));
  GridAbstraction problem = BuildGridAbstraction(world);
  TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  CcpOptions options = CcpOptionsFromWorld(world, 0);
  MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  return {std::move(problem), std::move(tables), options, std::move(optimum), std::move(baseline)};
}

MultiStartOptions FewStarts() {
  MultiStartOptions starts;
  starts.random_starts = 0;
  return starts;
}

TEST(MinReach, MetOnEveryShippedSmallWorld) {
  for (const char* name : {"paper_two_agent", "paper_three_agent", "long_valley"}) {
    const WorldSetup s = Load(name);
    ConstrainedOptions constraint;
    constraint.min_reach = 0.95 * s.optimum.initial_value;  // the baseline reaches the optimum
    const ConstrainedResult r =
        SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                               &s.baseline, s.optimum.initial_value, constraint);
    ASSERT_TRUE(r.met) << name << ": " << r.message;
    ASSERT_GE(r.run.best, 0);
    EXPECT_GE(r.run.starts[r.run.best].result.metrics.reach_avoid, constraint.min_reach) << name;
  }
}

TEST(MinReach, NoMoreCorrelatedThanThePenaltyFormAtEqualReach) {
  const WorldSetup s = Load("paper_two_agent");
  const MultiStartResult penalty =
      SynthesizeMultiStart(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                           &s.baseline, s.optimum.initial_value);
  const PolicyMetrics& p = penalty.starts[penalty.best].result.metrics;
  ConstrainedOptions constraint;
  constraint.min_reach = p.reach_avoid - 1e-9;
  const ConstrainedResult r =
      SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                             &s.baseline, s.optimum.initial_value, constraint);
  ASSERT_TRUE(r.met) << r.message;
  const PolicyMetrics& c = r.run.starts[r.run.best].result.metrics;
  EXPECT_GE(c.reach_avoid, constraint.min_reach);
  EXPECT_LE(c.total_correlation_bound, p.total_correlation_bound + 1e-3);
  EXPECT_LE(r.reach_weight, s.options.reach_weight);
}

// On paper_two_agent at v_min = 0.9 max, fail fast wins the objective at the
// lower reach weights while the baseline start of the same trial meets v_min
// less correlated than any best-objective start does. Every (weight, start)
// result counts: the returned one is the least correlated that meets v_min.
TEST(MinReach, ReturnsTheLeastCorrelatedFeasibleStartOfAnyTrial) {
  const WorldSetup s = Load("paper_two_agent");
  ConstrainedOptions constraint;
  constraint.min_reach = 0.9 * s.optimum.initial_value;
  const ConstrainedResult r =
      SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                             &s.baseline, s.optimum.initial_value, constraint);
  ASSERT_TRUE(r.met) << r.message;
  double least_any = HUGE_VAL;   // over every feasible (weight, start)
  double least_best = HUGE_VAL;  // over feasible best-objective starts only
  for (const ReachWeightTrial& t : r.trials) {
    ASSERT_EQ(t.starts.size(), 3u);
    const TrialStart* best = nullptr;
    for (const TrialStart& start : t.starts) {
      if (!start.ok) continue;
      if (best == nullptr || start.objective > best->objective) best = &start;
      if (start.reach_avoid >= constraint.min_reach) {
        least_any = std::min(least_any, start.total_correlation_bound);
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_EQ(t.reach_avoid, best->reach_avoid);
    if (best->reach_avoid >= constraint.min_reach) {
      least_best = std::min(least_best, best->total_correlation_bound);
    }
  }
  // The world exercises the fault: a best-objective-only rule does worse.
  EXPECT_LT(least_any, least_best - 1e-3);
  ASSERT_GE(r.run.best, 0);
  const PolicyMetrics& returned = r.run.starts[r.run.best].result.metrics;
  EXPECT_GE(returned.reach_avoid, constraint.min_reach);
  EXPECT_EQ(returned.total_correlation_bound, least_any);
}

TEST(MinReach, SaysAtOnceWhenTheConstraintExceedsTheMaximum) {
  const WorldSetup s = Load("paper_two_agent");
  ConstrainedOptions constraint;
  constraint.min_reach = 0.9999;  // above the maximum 0.99864
  ASSERT_GT(constraint.min_reach, s.optimum.initial_value);
  const ConstrainedResult r =
      SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                             &s.baseline, s.optimum.initial_value, constraint);
  EXPECT_FALSE(r.met);
  EXPECT_TRUE(r.trials.empty());
  EXPECT_TRUE(r.run.starts.empty());
  EXPECT_NE(r.message.find("cannot be met"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("0.9999"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("0.9986"), std::string::npos) << r.message;
}

TEST(MinReach, SaysWhenNoReachWeightMeetsTheConstraint) {
  const WorldSetup s = Load("paper_two_agent");
  ConstrainedOptions constraint;
  constraint.min_reach = 0.998;  // below the maximum 0.99864, above what pi_MD reaches
  constraint.max_reach_weight = 4.0;
  const ConstrainedResult r =
      SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                             &s.baseline, s.optimum.initial_value, constraint);
  EXPECT_FALSE(r.met);
  EXPECT_NE(r.message.find("was not met"), std::string::npos) << r.message;
  ASSERT_GE(r.run.best, 0);
  // The start that reaches the most, over every trial, is returned.
  double most = 0.0;
  for (const ReachWeightTrial& t : r.trials) {
    for (const TrialStart& start : t.starts) {
      if (start.ok) most = std::max(most, start.reach_avoid);
    }
  }
  EXPECT_LT(most, constraint.min_reach);
  EXPECT_EQ(r.run.starts[r.run.best].result.metrics.reach_avoid, most);
}

}  // namespace
}  // namespace hush
