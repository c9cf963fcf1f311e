#include "planning/evaluation.h"

#include <gtest/gtest.h>

#include "planning/baseline.h"
#include "planning/bounds.h"
#include "planning/occupancy.h"
#include "tests/fixture.h"

namespace hush {
namespace {

bool SameEstimate(const SuccessEstimate& a, const SuccessEstimate& b) {
  return a.episodes == b.episodes && a.successes == b.successes && a.collisions == b.collisions &&
         a.water == b.water && a.timeouts == b.timeouts && a.mean_steps == b.mean_steps;
}

TEST(PolicyFigures, EveryFigureIsTheOneItsDefinitionGives) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  const Policy policy = ReadPolicyCsv(testing::ReferencePolicy("paper_two_agent"), problem.game);
  EvaluationOptions options;
  options.q = {0.0, 0.3, 1.0};
  options.loss_probability = 0.2;
  options.rollouts.episodes = 3000;
  options.rollouts.seed = 5;
  std::vector<double> progress;
  const PolicyFigures figures =
      ComputePolicyFigures(problem.game, problem.analysis, policy, options,
                           [&](double q, const SuccessEstimate&) { progress.push_back(q); });
  EXPECT_EQ(progress, options.q);

  const PolicyMetrics exact = EvaluatePolicy(problem.game, problem.analysis, policy);
  const double c = exact.total_correlation_bound, v = exact.reach_avoid;
  const double l = exact.expected_length;
  EXPECT_EQ(figures.metrics.reach_avoid, v);
  EXPECT_EQ(figures.imaginary_play_bound, ImaginaryPlayBound(c, v));
  EXPECT_EQ(figures.geometric_loss_bound, GeometricLossBound(c, v, l, 0.2));
  ASSERT_EQ(figures.intermittent_bound.size(), 3u);
  ASSERT_EQ(figures.intermittent.size(), 3u);

  const PolicyExecutor executor(problem.game, problem.analysis, policy);
  for (size_t k = 0; k < options.q.size(); ++k) {
    EXPECT_EQ(figures.intermittent_bound[k], IntermittentBound(c, v, l, options.q[k]));
    // q = 0 and q = 1 are the full and no-communication runs themselves.
    const double q = options.q[k];
    const CommunicationModel comm = q == 0.0   ? CommunicationModel::Full()
                                    : q == 1.0 ? CommunicationModel::Never()
                                               : CommunicationModel::Bernoulli(q);
    EXPECT_TRUE(SameEstimate(figures.intermittent[k], executor.Estimate(comm, options.rollouts)))
        << "q = " << q;
  }
  EXPECT_TRUE(SameEstimate(figures.no_comm,
                           executor.Estimate(CommunicationModel::Never(), options.rollouts)));
  EXPECT_TRUE(SameEstimate(figures.full_comm,
                           executor.Estimate(CommunicationModel::Full(), options.rollouts)));
  EXPECT_TRUE(
      SameEstimate(figures.geometric_loss,
                   executor.Estimate(CommunicationModel::GeometricLoss(0.2), options.rollouts)));
  // Without communication the reference baseline fails far more often.
  EXPECT_LT(figures.no_comm.rate, figures.full_comm.rate - 0.05);
}

}  // namespace
}  // namespace hush
