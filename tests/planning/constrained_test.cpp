#include "planning/constrained.h"

#include <gtest/gtest.h>

#include "abstraction/world_settings.h"
#include "planning/baseline.h"
#include "tests/fixture.h"

namespace hush {
namespace {

struct WorldSetup {
  GridProblem problem;
  TransientTables tables;
  CcpOptions options;
  MaxReachAvoid optimum;
  Policy baseline;
};

WorldSetup Load(const std::string& name) {
  const WorldSpec world = LoadWorld(testing::WorldPath(name));
  GridProblem problem = BuildGridProblem(world);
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

TEST(MinReach, SaysWhenTheConstraintCannotBeMet) {
  const WorldSetup s = Load("paper_two_agent");
  ConstrainedOptions constraint;
  constraint.min_reach = 0.9999;  // above the maximum 0.99864
  constraint.max_reach_weight = 4.0;
  const ConstrainedResult r =
      SynthesizeWithMinReach(s.problem.game, s.problem.analysis, s.tables, s.options, FewStarts(),
                             &s.baseline, s.optimum.initial_value, constraint);
  EXPECT_FALSE(r.met);
  EXPECT_NE(r.message.find("cannot be met"), std::string::npos) << r.message;
  EXPECT_GE(r.run.best, 0);
}

}  // namespace
}  // namespace hush
