// The occupancy-measure programs of the paper, all of one shape:
//   maximize   sum_{s,a} x(s,a) c(s,a) + w * sum_{s,a} x(s,a) log(y_s / x(s,a))
//   subject to the flow constraints of the transient states (appendix D),
// where s ranges over transient joint states (terminal T u D' rewards are
// folded into c through the transition into them). w = 0 gives the baseline LP;
// the CCP subproblem and the entropy initial guess have w > 0 and c that
// includes the log prior, the length cost and the terminal rewards.
#pragma once

#include <span>
#include <vector>

#include "planning/markov_game.h"
#include "planning/reach_avoid.h"
#include "planning/transition_kernel.h"

namespace hush {

// The transient state-action pairs above which a game counts as large: its
// tables are not stored (BuildTransientTables) and the CCP streams
// (CcpLayout::kAuto in ccp.h). A dense array of that many doubles is 34 MB;
// four agents on 16 cells have 27 million pairs, the paper's worlds at most
// 727,000.
inline constexpr double kStreamedPairs = 4194304.0;

// Whether `game` is large in that sense.
bool IsLargeGame(const MarkovGame& game, const ReachAvoidAnalysis& analysis);

// Per (transient slot j, joint action a) tables of a game, layout j * |A| + a.
// Not stored (the vectors empty, `stored` false) for a large game: its users
// compute the rows they need (TargetProbabilityRow) or build them (StoredTables).
struct TransientTables {
  int num_actions = 0;
  bool stored = true;
  std::vector<double> target_probability;  // P(s_{t+1} in T | s_j, a), swaps excluded
  std::vector<double> step_length;         // 1 + P(the step ends the episode | s_j, a)
  std::vector<double> transition_entropy;  // H(T(s_j, a, .)) = sum_i H(T^i), nats
};

enum class TableStorage { kAuto, kStored };

// The tables; kAuto leaves a large game's unstored.
TransientTables BuildTransientTables(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     TableStorage storage = TableStorage::kAuto);

// `tables` if stored, else the stored tables built into `built`.
const TransientTables& StoredTables(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    const TransientTables& tables, TransientTables& built);

// Row j of target_probability (|A| entries), from the table or computed as
// BuildTransientTables computes it: `kernel` bound to transient state j by
// Bind (successors included), `scratch` any vector.
void TargetProbabilityRow(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                          const TransientTables& tables, long long j, TransitionKernel& kernel,
                          std::vector<double>& scratch, std::span<double> out);

// out(j, a) = sum over absorbing successors s' of T(s_j, a, s') * terminal[s']
// plus, for a game whose swaps collide, the sum over the steps that swap two
// agents of T(s_j, a, s') * swap_terminal[s'] (the value of the collided copy
// of s'; those steps count only there). Both are indexed by joint state;
// transient entries of `terminal` are ignored, and swap_terminal may be empty
// when the game has no swap collisions.
std::vector<double> PullBackTerminal(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     std::span<const double> terminal,
                                     std::span<const double> swap_terminal);

}  // namespace hush
