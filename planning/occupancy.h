// Occupancy measures of a stationary joint policy and the quantities of the
// paper built on them: reach-avoid probability, expected length and the
// total-correlation bound C-bar (section 8, appendix B; with the end state).
#pragma once

#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"

namespace hush {

// Row function of a sparse policy; transient states without a row are uniform
// (the paper's convention for states of zero occupancy).
PolicyRowFn RowsOf(const Policy& policy);

// y(s) for every joint state: expected visits for transient states, the
// probability of absorption (= x(s, epsilon)) for T u D' states, 0 otherwise.
// x(s, a) = y(s) pi(a | s). Solved exactly (sparse LU / BiCGSTAB).
// In a game whose swaps collide, swap_end_visits[s] is the probability of
// ending in the collided copy of s (a swap into s, then the end action);
// empty otherwise.
struct OccupancyMeasure {
  std::vector<double> state_visits;
  std::vector<double> swap_end_visits;
};

OccupancyMeasure ComputeOccupancy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                  const PolicyRowFn& policy);

// Local occupancy measures x_i(s^i, a^i) of agent i, with the end action as
// the last column: layout [s^i * (|A_i| + 1) + a^i], a^i = |A_i| is epsilon.
std::vector<std::vector<double>> LocalOccupancies(const MarkovGame& game,
                                                  const ReachAvoidAnalysis& analysis,
                                                  const PolicyRowFn& policy,
                                                  const OccupancyMeasure& occupancy);

// Occupancy (transient visits and absorption probabilities) from a dense policy
// and its transient visits.
OccupancyMeasure OccupancyFromVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const PolicyRowFn& policy, const std::vector<double>& visits);

// Row function of a dense policy over transient slots (layout j * |A| + a).
PolicyRowFn DenseRows(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      std::span<const double> policy);

// The lowest transient joint state that `policy` reaches from the initial
// state and from which it never ends (see ImproperPolicyError), or -1.
int NeverEndingState(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                     const PolicyRowFn& policy, int threads = 0);

// Expected visits y_j of the transient slots under `policy` (sparse solve of
// (I - P_pi^T) y = e_{s0}); the row function is called from `threads` threads.
// Throws ImproperPolicyError when the policy never ends from a state it
// reaches (and from ComputeOccupancy and EvaluatePolicy, which call it).
std::vector<double> TransientVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    const PolicyRowFn& policy, int threads = 0);
// The same for a dense policy over transient slots (layout j * |A| + a).
std::vector<double> TransientVisits(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                    std::span<const double> policy, int threads = 0);

struct PolicyMetrics {
  double reach_avoid = 0.0;              // v_full: P(reach T before the avoid set)
  double expected_length = 0.0;          // l_full = sum over all (s, a) incl. epsilon of x
  double total_correlation_bound = 0.0;  // C-bar, nats
};

PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const PolicyRowFn& policy, const OccupancyMeasure& occupancy);
PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const Policy& policy);
// With the local occupancies already computed (LocalOccupancies of the same).
PolicyMetrics EvaluatePolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                             const PolicyRowFn& policy, const OccupancyMeasure& occupancy,
                             const std::vector<std::vector<double>>& local);

// Joint policy entropy sum_{s transient, a} x log(y / x), nats.
double JointPolicyEntropy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                          const PolicyRowFn& policy, const OccupancyMeasure& occupancy);
// sum_i sum_{s^i, a^i incl. epsilon} x_i log(y_i / x_i), nats.
double LocalPolicyEntropySum(const std::vector<std::vector<double>>& local_occupancies,
                             const MarkovGame& game);

}  // namespace hush
