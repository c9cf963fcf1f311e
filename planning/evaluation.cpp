#include "planning/evaluation.h"

#include "planning/bounds.h"

namespace hush {

PolicyFigures ComputePolicyFigures(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                   const Policy& policy, const EvaluationOptions& options,
                                   const EvaluationProgress& progress) {
  PolicyFigures figures;
  // Exact metrics and the theorems' bounds.
  figures.metrics = EvaluatePolicy(game, analysis, policy);
  const double c = figures.metrics.total_correlation_bound;
  const double v = figures.metrics.reach_avoid;
  const double l = figures.metrics.expected_length;
  figures.imaginary_play_bound = ImaginaryPlayBound(c, v);
  figures.geometric_loss_bound = GeometricLossBound(c, v, l, options.loss_probability);
  for (double q : options.q) figures.intermittent_bound.push_back(IntermittentBound(c, v, l, q));
  if (!game.swaps_collide()) {
    const MarkovGame swapping = game.WithSwapCollisions();
    figures.reach_avoid_swaps_counted =
        EvaluatePolicy(swapping, AnalyzeReachAvoid(swapping), policy).reach_avoid;
  }

  // Monte Carlo: no, full and geometric loss, then Algorithm 2 over the q
  // list, whose q = 0 and q = 1 are the full and no-communication runs
  // themselves (one figure per link wherever it is shown).
  const PolicyExecutor executor(game, analysis, policy);
  figures.no_comm = executor.Estimate(CommunicationModel::Never(), options.rollouts);
  figures.full_comm = executor.Estimate(CommunicationModel::Full(), options.rollouts);
  figures.geometric_loss = executor.Estimate(
      CommunicationModel::GeometricLoss(options.loss_probability), options.rollouts);
  for (double q : options.q) {
    figures.intermittent.push_back(
        q == 0.0   ? figures.full_comm
        : q == 1.0 ? figures.no_comm
                   : executor.Estimate(CommunicationModel::Bernoulli(q), options.rollouts));
    if (progress) progress(q, figures.intermittent.back());
  }
  return figures;
}

}  // namespace hush
