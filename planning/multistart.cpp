#include "planning/multistart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "base/parallel.h"
#include "base/random.h"
#include "planning/internal/streamed_ccp.h"
#include "planning/occupancy.h"

namespace hush {
namespace {

ProgramSolution StartFromPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                std::vector<double> policy) {
  ProgramSolution start;
  start.visits = TransientVisits(game, analysis, DenseRows(game, analysis, policy), 1);
  start.policy = std::move(policy);
  start.status = SolveStatus::kConverged;
  return start;
}

// A random soft policy: softmax of 2 * Gaussian-like noise per (state, action).
std::vector<double> RandomPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                 std::uint64_t seed) {
  const int actions = game.num_joint_actions();
  std::vector<double> policy(analysis.transient.size() * actions);
  RandomStream random(seed);
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    double sum = 0.0;
    for (int a = 0; a < actions; ++a) {
      // Sum of 4 uniforms, centred: close to a normal with variance 1/3.
      double noise = 0.0;
      for (int k = 0; k < 4; ++k) noise += random.Uniform();
      const double p = std::exp(2.0 * std::sqrt(3.0) * (noise - 2.0));
      policy[j * actions + a] = p;
      sum += p;
    }
    for (int a = 0; a < actions; ++a) policy[j * actions + a] /= sum;
  }
  return policy;
}

// The seed of the random start `name` (random-<k>).
std::uint64_t RandomSeed(const MultiStartOptions& starts, const std::string& name) {
  return starts.seed * 0x100000001b3ULL + std::stoull(name.substr(7));
}

// The rows of the baseline start: pi_base mixed with uniform.
PolicyRowFn BaselineStartRows(const MarkovGame& game, const Policy& baseline,
                              const MultiStartOptions& starts) {
  const int actions = game.num_joint_actions();
  const double mix = starts.baseline_mix;
  return [&baseline, actions, mix](int s, std::span<double> row) {
    RowsOf(baseline)(s, row);
    for (int a = 0; a < actions; ++a) row[a] = (1.0 - mix) * row[a] + mix / actions;
  };
}

// The CCP from the start called `name` (see multistart.h).
MinDependencyResult RunStart(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const TransientTables& tables, const CcpOptions& options,
                             const MultiStartOptions& starts, const Policy* baseline,
                             const std::string& name,
                             const std::function<void(const CcpIterate&)>& progress) {
  TransientTables built;
  const TransientTables& stored = StoredTables(game, analysis, tables, built);
  if (name == "entropy") return SynthesizeMinDependency(game, analysis, stored, options, progress);
  const int actions = game.num_joint_actions();
  ProgramSolution start;
  if (name == "reach") {
    // max v - delta_r l + w H with delta_r = 1.25 w log|A| (bounded).
    const double w = starts.reach_entropy_weight;
    const double delta = 1.25 * w * std::log(static_cast<double>(actions));
    std::vector<double> reward(stored.step_length.size());
    for (size_t k = 0; k < reward.size(); ++k) {
      reward[k] =
          options.reach_weight * stored.target_probability[k] - delta * stored.step_length[k];
    }
    start = SolveSoftBellman(game, analysis, reward, w, nullptr, options.soft);
  } else if (name == "baseline") {
    std::vector<double> policy(analysis.transient.size() * actions);
    std::vector<double> row(actions);
    const PolicyRowFn rows = RowsOf(*baseline);
    for (size_t j = 0; j < analysis.transient.size(); ++j) {
      rows(analysis.transient[j], row);
      for (int a = 0; a < actions; ++a) {
        policy[j * actions + a] =
            (1.0 - starts.baseline_mix) * row[a] + starts.baseline_mix / actions;
      }
    }
    start = StartFromPolicy(game, analysis, std::move(policy));
  } else {
    start = StartFromPolicy(game, analysis, RandomPolicy(game, analysis, RandomSeed(starts, name)));
  }
  return SynthesizeMinDependencyFrom(game, analysis, stored, options, std::move(start), progress);
}

}  // namespace

std::vector<std::string> SynthesisWarnings(const MinDependencyResult& result,
                                           double max_reach_avoid, int starts) {
  std::vector<std::string> warnings;
  if (!result.ok) {
    warnings.push_back("the convex-concave procedure failed: " + result.failure);
    return warnings;
  }
  const double v = result.metrics.reach_avoid;
  if (v < 0.5 * max_reach_avoid && starts <= 1) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "pi_MD reaches the goals with probability %.3f only, less than half of the "
                  "best possible %.3f: the convex-concave procedure settled on a 'fail fast' "
                  "optimum. Run more CCP starts (--starts K, without --single-start), ask for "
                  "a reach level with --min-reach (or --min-reach-fraction), or lower the "
                  "correlation weight.",
                  v, max_reach_avoid);
    warnings.push_back(text);
  } else if (v < 0.5 * max_reach_avoid) {
    char text[640];
    std::snprintf(text, sizeof text,
                  "pi_MD reaches the goals with probability %.3f only, less than half of the "
                  "best possible %.3f: a 'fail fast' optimum, and the best objective of all %d "
                  "CCP starts, so at this correlation weight the objective itself prefers "
                  "failing to correlating. Lower the correlation weight (beta, "
                  "synthesis.correlation_weight; `hush tradeoff` shows v_full against it), or "
                  "ask for a reach level with --min-reach (or --min-reach-fraction).",
                  v, max_reach_avoid, starts);
    warnings.push_back(text);
  }
  return warnings;
}

std::vector<std::string> MultiStartWarnings(const MultiStartResult& result,
                                            double max_reach_avoid) {
  if (result.best < 0) {
    return {"every CCP start failed; no minimum-dependency policy was found"};
  }
  const StartOutcome& best = result.starts[result.best];
  std::vector<std::string> warnings =
      SynthesisWarnings(best.result, max_reach_avoid, static_cast<int>(result.starts.size()));
  // The paper's single start would have answered much worse: local optima.
  for (const StartOutcome& s : result.starts) {
    if (s.name != "entropy" || &s == &best || !std::isfinite(best.objective)) continue;
    const double gap = best.objective - s.objective;
    if (gap > 0.05 + 0.1 * std::abs(best.objective) || !std::isfinite(s.objective)) {
      char text[512];
      std::snprintf(text, sizeof text,
                    "the CCP has several local optima here: the paper's single start (entropy) "
                    "ends at objective %.4f (v_full %.3f), the best start (%s) at %.4f (v_full "
                    "%.3f). hush returns the best; more starts (--starts) may find a better one, "
                    "and --min-reach fixes the reach level.",
                    s.objective, s.result.metrics.reach_avoid, best.name.c_str(), best.objective,
                    best.result.metrics.reach_avoid);
      warnings.push_back(text);
    }
  }
  return warnings;
}

std::vector<std::string> MultiStartNames(const MultiStartOptions& starts, bool with_baseline) {
  std::vector<std::string> names;
  if (starts.entropy_start) names.push_back("entropy");
  if (starts.reach_start) names.push_back("reach");
  if (starts.baseline_start && with_baseline) names.push_back("baseline");
  for (int k = 0; k < starts.random_starts; ++k) names.push_back("random-" + std::to_string(k + 1));
  return names;
}

MultiStartResult SynthesizeMultiStart(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                      const TransientTables& tables, const CcpOptions& options,
                                      const MultiStartOptions& starts, const Policy* baseline,
                                      double max_reach_avoid, const MultiStartProgress& progress) {
  // The starts' names, in order; each is built inside its own task.
  const std::vector<std::string> names = MultiStartNames(starts, baseline != nullptr);

  MultiStartResult result;
  result.starts.resize(names.size());
  CcpOptions inner = options;
  inner.soft.threads = 1;  // parallel across starts instead
  // A large game: the streamed path, on one shared StreamedGame.
  std::shared_ptr<const internal::StreamedGame> streamed;
  PolicyRowFn baseline_rows;
  if (UsesStreamedLayout(game, analysis, options)) {
    streamed = std::make_shared<const internal::StreamedGame>(game, analysis);
    if (baseline != nullptr) baseline_rows = BaselineStartRows(game, *baseline, starts);
  }
  auto run = [&](int i) {
    StartOutcome& out = result.starts[i];
    out.name = names[i];
    std::function<void(const CcpIterate&)> report;
    if (progress) {
      report = [&progress, i](const CcpIterate& it) { progress(i, it); };
    }
    out.result = streamed
                     ? internal::SynthesizeStreamed(
                           streamed, inner, names[i], baseline_rows,
                           names[i].rfind("random-", 0) == 0 ? RandomSeed(starts, names[i]) : 0,
                           starts.reach_entropy_weight, report)
                     : RunStart(game, analysis, tables, inner, starts, baseline, names[i], report);
    out.objective = out.result.ok && !out.result.trace.empty()
                        ? out.result.trace.back().objective
                        : -std::numeric_limits<double>::infinity();
  };
  // Each start a task of its own: they take 190 to 320 s on four robots.
  ParallelTasks(static_cast<int>(names.size()), starts.threads, run);
  for (size_t i = 0; i < result.starts.size(); ++i) {
    if (!std::isfinite(result.starts[i].objective)) continue;
    if (result.best < 0 || result.starts[i].objective > result.starts[result.best].objective) {
      result.best = static_cast<int>(i);
    }
  }
  result.warnings = MultiStartWarnings(result, max_reach_avoid);
  return result;
}

}  // namespace hush
