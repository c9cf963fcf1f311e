#include "planning/transient_program.h"

#include <algorithm>

#include "planning/transition_kernel.h"

namespace hush {

std::vector<double> PullBackTerminal(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     std::span<const double> terminal,
                                     std::span<const double> swap_terminal) {
  const int actions = game.num_joint_actions();
  std::vector<double> out(analysis.transient.size() * actions, 0.0);
  TransitionKernel kernel(game);
  std::vector<double> values;
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    kernel.Bind(analysis.transient[j]);
    values.resize(kernel.num_successors());
    bool any = false;
    for (int k = 0; k < kernel.num_successors(); ++k) {
      const int next = kernel.successors()[k];
      values[k] = analysis.IsAbsorbing(next) ? terminal[next] : 0.0;
    }
    for (int k : kernel.swap_slots()) values[k] = swap_terminal[kernel.successors()[k]];
    for (int k = 0; k < kernel.num_successors(); ++k) any = any || values[k] != 0.0;
    if (any) kernel.PullBack(values, std::span<double>(out.data() + j * actions, actions));
  }
  return out;
}

bool IsLargeGame(const MarkovGame& game, const ReachAvoidAnalysis& analysis) {
  return static_cast<double>(analysis.transient.size()) * game.num_joint_actions() > kStreamedPairs;
}

const TransientTables& StoredTables(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    const TransientTables& tables, TransientTables& built) {
  if (tables.stored) return tables;
  built = BuildTransientTables(game, analysis, TableStorage::kStored);
  return built;
}

void TargetProbabilityRow(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                          const TransientTables& tables, long long j, TransitionKernel& kernel,
                          std::vector<double>& scratch, std::span<double> out) {
  const int actions = game.num_joint_actions();
  if (tables.stored) {
    std::copy(tables.target_probability.begin() + j * actions,
              tables.target_probability.begin() + (j + 1) * actions, out.begin());
    return;
  }
  // As PullBackTerminal of the target indicator: swaps never reach T.
  scratch.resize(kernel.num_successors());
  bool any = false;
  for (int k = 0; k < kernel.num_successors(); ++k) {
    const int next = kernel.successors()[k];
    scratch[k] = analysis.IsAbsorbing(next) && game.IsTarget(next) ? 1.0 : 0.0;
  }
  for (int k : kernel.swap_slots()) scratch[k] = 0.0;
  for (int k = 0; k < kernel.num_successors(); ++k) any = any || scratch[k] != 0.0;
  std::fill(out.begin(), out.end(), 0.0);
  if (any) kernel.PullBack(scratch, out);
}

TransientTables BuildTransientTables(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     TableStorage storage) {
  TransientTables tables;
  tables.num_actions = game.num_joint_actions();
  if (storage == TableStorage::kAuto && IsLargeGame(game, analysis)) {
    tables.stored = false;
    return tables;
  }
  std::vector<double> is_target(game.num_joint_states(), 0.0);
  std::vector<double> is_absorbing(game.num_joint_states(), 0.0);
  for (int s : analysis.absorbing) {
    is_absorbing[s] = 1.0;
    is_target[s] = game.IsTarget(s) ? 1.0 : 0.0;
  }
  // A collided copy (a swap) ends the episode outside T.
  const std::vector<double> never(game.swaps_collide() ? game.num_joint_states() : 0, 0.0);
  const std::vector<double> always(never.size(), 1.0);
  tables.target_probability = PullBackTerminal(game, analysis, is_target, never);
  tables.step_length = PullBackTerminal(game, analysis, is_absorbing, always);
  for (double& l : tables.step_length) l += 1.0;

  // Joint transition entropy is the sum of the local ones (independent agents).
  tables.transition_entropy.assign(tables.step_length.size(), 0.0);
  std::vector<int> locals(game.num_agents());
  for (size_t j = 0; j < analysis.transient.size(); ++j) {
    game.DecodeState(analysis.transient[j], locals);
    for (int a = 0; a < tables.num_actions; ++a) {
      double h = 0.0;
      for (int i = 0; i < game.num_agents(); ++i) {
        h += game.agent(i).TransitionEntropy(locals[i], game.LocalAction(a, i));
      }
      tables.transition_entropy[j * tables.num_actions + a] = h;
    }
  }
  return tables;
}

}  // namespace hush
