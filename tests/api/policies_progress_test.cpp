// SynthesizePiMd's progress (api/policies.h): units that only grow, end at
// the total, and, on the streamed path, move during the initial guess (a
// unit as each solve of its multiplier search ends) instead of only when it
// has ended.
#include <gtest/gtest.h>

#include <mutex>
#include <vector>

#include "abstraction/world_settings.h"
#include "api/policies.h"
#include "planning/baseline.h"
#include "planning/transient_program.h"
#include "tests/fixture.h"

namespace hush {
namespace {

struct Units {
  long long done = 0;
  long long total = 0;
};

std::vector<Units> ProgressOf(CcpLayout layout, bool multistart) {
  const WorldSpec world = LoadWorld(testing::WorldPath("paper_two_agent"));
  const GridAbstraction problem = BuildGridAbstraction(world);
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveMaxReachAvoid(problem.game, problem.analysis, tables);
  const Policy baseline = GreedyBaseline(problem.game, problem.analysis, tables, optimum);
  MinDependencyRequest request = MinDependencyRequestFromWorld(world, 2);
  request.ccp.iterations = 3;
  request.ccp.layout = layout;
  request.multistart = multistart;
  std::mutex mutex;
  std::vector<Units> calls;
  SynthesizePiMd(problem, tables, request, baseline, optimum.initial_value,
                 [&](long long done, long long total) {
                   std::lock_guard lock(mutex);
                   calls.push_back({done, total});
                 });
  return calls;
}

void ExpectGrowingToTheTotal(const std::vector<Units>& calls) {
  ASSERT_FALSE(calls.empty());
  for (size_t k = 1; k < calls.size(); ++k) {
    EXPECT_GT(calls[k].done, calls[k - 1].done) << k;
    EXPECT_EQ(calls[k].total, calls[0].total) << k;
  }
  EXPECT_EQ(calls.back().done, calls.back().total);
}

TEST(PiMdProgress, TheStreamedInitialGuessMovesTheBarAsItsSolvesEnd) {
  const std::vector<Units> calls = ProgressOf(CcpLayout::kStreamed, false);
  ExpectGrowingToTheTotal(calls);
  EXPECT_EQ(calls.back().total, kInitialGuessUnits + 3);
  // Its solves, then its row 0, then the 3 iterations.
  EXPECT_GT(calls.size(), 1u + 3u);
  EXPECT_EQ(calls.front().done, 1);
}

TEST(PiMdProgress, TheDenseInitialGuessCountsWhenItEnds) {
  const std::vector<Units> calls = ProgressOf(CcpLayout::kDense, false);
  ExpectGrowingToTheTotal(calls);
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls.front().done, kInitialGuessUnits);
}

TEST(PiMdProgress, EveryStartOfAStreamedMultiStartAddsUpToTheTotal) {
  ExpectGrowingToTheTotal(ProgressOf(CcpLayout::kStreamed, true));
}

}  // namespace
}  // namespace hush
