// The CCP of a large game (CcpLayout::kStreamed, ccp.h): the same programs
// as the dense path, solved on joint action classes (ActionClasses), with
// nothing of size |S| x |A| held:
//  - a program's reward is factored: c(j, c) = step * L(j, c) + sum over
//    terminal successors of T(s_j, c, s') t(s') + sum_i u_i(s^i, c^i), with
//    L = 1 + P(the step ends the episode). The terminal values are folded
//    into the successor values of the one pull-back a backup makes;
//  - a backup keeps, per transient slot, what the CCP needs of its policy
//    (class entropy, agents' class marginals, the end-action mass by each
//    agent's next local state, target and absorption mass): after the visits
//    these give v_full, l_full, C-bar and the next linearization exactly;
//  - a policy is regenerated from the values its backup read when it is
//    needed in full (the returned pi_MD).
// Figures agree with the dense path to rounding (tests/planning/
// streamed_ccp_test.cpp), not bit for bit: sums run in another order.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planning/action_classes.h"
#include "planning/ccp_types.h"
#include "planning/internal/transient_chain.h"
#include "planning/policy.h"

namespace hush::internal {

// What the streamed programs of one game share: its action classes, the
// chain pattern and where each slot's summary lies. Built once per game.
struct StreamedGame {
  StreamedGame(const MarkovGame& game, const ReachAvoidAnalysis& analysis);

  const MarkovGame& game;
  const ReachAvoidAnalysis& analysis;
  std::shared_ptr<const ActionClasses> classes;
  std::shared_ptr<const ChainPattern> pattern;
  // Per slot: the first entry of its summary (SummaryLayout) in a solution's
  // `summary`; the last entry is the total.
  std::vector<long long> summary_start;
  // Per agent and local state: where its classes and end action start in a
  // class-level local occupancy (LocalClassOccupancies); the last entry of
  // each agent is its total.
  std::vector<std::vector<int>> local_start;
};

// The reward of one program over joint classes (see the top of this file).
struct FactoredReward {
  std::vector<std::vector<double>> local;  // per agent: u_i, indexed by ActionClasses::Offset + c
  // Per end (EndOfCode of a successor code, internal/transient_chain.h): t of
  // ending at absorbing joint state s (index s), or, where swaps collide, in
  // the collided copy of s (index |S| + s).
  std::vector<double> end;
  double step = 0.0;  // per step, the end step included
};

// One program's solution: what a ProgramSolution holds, without the policy.
struct StreamedSolution {
  SolveStatus status = SolveStatus::kSolverFailure;
  std::string message;
  int iterations = 0;
  double seconds = 0.0;
  double objective = 0.0;
  std::vector<double> value;         // V after the last backup (the next warm start)
  std::vector<double> policy_value;  // V the last backup read: its softmax is the policy
  std::vector<double> visits;        // y_j
  std::vector<double> summary;       // per-slot summaries of the policy (StreamedGame)
  std::shared_ptr<const FactoredReward> reward;
  double weight = 0.0;  // entropy weight of the program
  double shift = 0.0;   // length multiplier: the program's step is reward->step - shift
};

// Class-level local occupancies x_i(s^i, c^i), the end action last in each
// local state (StreamedGame::local_start), from a solution's visits and
// summaries.
std::vector<std::vector<double>> LocalClassOccupancies(const StreamedGame& streamed,
                                                       const StreamedSolution& solution);

// v_full, l_full and C-bar of a solution, with its local occupancies.
PolicyMetrics StreamedMetrics(const StreamedGame& streamed, const StreamedSolution& solution,
                              const std::vector<std::vector<double>>& local);

// The pi_MD of a streamed CCP: the class policy of its last solution,
// expanded to joint actions by each agent's split q_i(a | s, class of a).
struct StreamedPolicy {
  std::shared_ptr<const ActionClasses> classes;
  StreamedSolution solution;  // visits and summaries dropped
  // Per agent: q_i(a | s, c(a)), layout s * |A_i| + a.
  std::vector<std::vector<double>> split;
  // A start returned as it is (no iterations): its rows over joint actions.
  PolicyRowFn start_rows;
};

// The sparse policy of `policy` on its game.
Policy ExpandStreamedPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                            const StreamedPolicy& policy, int threads);

// The streamed CCP from the start `name` of the multi-start (entropy: the
// paper's initial guess; reach; baseline: `baseline_rows`; random-<k>: the
// seeded random policy of that start), as SynthesizeMinDependency and
// SynthesizeMultiStart run it.
MinDependencyResult SynthesizeStreamed(const std::shared_ptr<const StreamedGame>& streamed,
                                       const CcpOptions& options, const std::string& name,
                                       const PolicyRowFn& baseline_rows, std::uint64_t seed,
                                       double reach_entropy_weight,
                                       const std::function<void(const CcpIterate&)>& progress);

}  // namespace hush::internal
