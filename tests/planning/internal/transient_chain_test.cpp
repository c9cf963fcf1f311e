// The visits of a large chain (internal/transient_chain.h), whose transposed
// products sum the parts of the rows separately and may run on threads:
// they solve (I - P)^T y = e_{s0}, checked against the policy pushed through
// the kernel directly, and are the same bits on one thread and on two.
#include "planning/internal/transient_chain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "planning/transition_kernel.h"
#include "tests/fixture.h"

namespace hush::internal {
namespace {

// A seeded random policy: each transient state's row drawn afresh, with
// every action's probability at least a tenth of uniform (so it ends).
PolicyRowFn RandomRows(int actions, std::uint64_t seed) {
  return [actions, seed](int joint_state, std::span<double> row) {
    std::mt19937_64 random(seed + static_cast<std::uint64_t>(joint_state));
    std::uniform_real_distribution<double> draw(0.1, 1.0);
    double sum = 0.0;
    for (int a = 0; a < actions; ++a) sum += row[a] = draw(random);
    for (int a = 0; a < actions; ++a) row[a] /= sum;
  };
}

// The largest |y - P^T y - e_{s0}| entry over the transient slots, with P
// from the policy's rows pushed forward through the kernel (no chain).
double VisitsResidual(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      const PolicyRowFn& rows, const std::vector<double>& visits) {
  const long long n = static_cast<long long>(analysis.transient.size());
  std::vector<double> inflow(n, 0.0);
  inflow[analysis.transient_slot[game.initial_state()]] = 1.0;
  TransitionKernel kernel(game);
  std::vector<double> row(game.num_joint_actions());
  for (long long j = 0; j < n; ++j) {
    kernel.Bind(analysis.transient[j]);
    rows(analysis.transient[j], row);
    std::vector<double> next(kernel.num_successors());
    kernel.PushForward(row, next);
    std::vector<int> codes(kernel.num_successors());
    SuccessorCodes(game, analysis, kernel, codes);
    for (int k = 0; k < kernel.num_successors(); ++k) {
      if (codes[k] >= 0) inflow[codes[k]] += visits[j] * next[k];
    }
  }
  double largest = 0.0;
  for (long long j = 0; j < n; ++j) largest = std::max(largest, std::abs(visits[j] - inflow[j]));
  return largest;
}

TEST(TransientChain, LargeChainVisitsSolveTheirSystemOnAnyThreadCount) {
  // 43,679 transient slots: the transposed products run in 4 parts.
  const GridAbstraction problem = testing::LoadAbstraction("four_agent_4x4");
  const MarkovGame& game = problem.game;
  const ReachAvoidAnalysis& analysis = problem.analysis;
  ASSERT_GT(analysis.transient.size(), 4u * 8192u);
  const PolicyRowFn rows = RandomRows(game.num_joint_actions(), 19);
  auto pattern = std::make_shared<const ChainPattern>(game, analysis);
  std::vector<std::vector<double>> visits;
  for (int threads : {1, 2}) {
    TransientChainSolver chain(game, analysis, pattern);
    chain.set_threads(threads);
    chain.SetPolicy(rows, threads);
    // As the streamed CCP solves a large chain's visits: BiCGSTAB alone.
    visits.push_back(chain.TryVisits(500));
    ASSERT_FALSE(visits.back().empty()) << threads << " threads: no convergence";
  }
  // Visits of the start at least 1; the solve's tolerance is 1e-12 relative.
  const double start = visits[0][analysis.transient_slot[game.initial_state()]];
  EXPECT_GE(start, 1.0);
  const double total = [&] {
    double sum = 0.0;
    for (double y : visits[0]) sum += y;
    return sum;
  }();
  EXPECT_LE(VisitsResidual(game, analysis, rows, visits[0]), 1e-9 * total);
  for (size_t j = 0; j < visits[0].size(); ++j) {
    ASSERT_EQ(visits[0][j], visits[1][j]) << "slot " << j;
  }
}

}  // namespace
}  // namespace hush::internal
