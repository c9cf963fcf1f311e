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
//    needed in full (the returned pi_MD);
//  - the next program starts from the last policy's value under its reward,
//    whose one-step gains the summaries give (SummarizedGains).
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
  // t is factored: t(s') = target_end [s' in T] + sum_i local_end[i][s'^i]
  // (a collided copy is in no T), so a summarized policy's gain under this
  // reward needs no backup (the evaluated warm start, StreamedSoftSolver).
  double target_end = 0.0;
  std::vector<std::vector<double>> local_end;  // per agent and local state
  // t per end (EndOfCode of a successor code, internal/transient_chain.h),
  // from the factors (FillEnds): ending at absorbing joint state s (index
  // s), or, where swaps collide, in the collided copy of s (index |S| + s).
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
  // Which policy the solver's chain held when this solution was returned
  // (its rows change with every backup); 0: none.
  long long chain_stamp = 0;
};

// The streamed soft value iteration in Newton form (soft_bellman.h) of one
// game, keeping the chain between programs.
class StreamedSoftSolver {
 public:
  StreamedSoftSolver(std::shared_ptr<const StreamedGame> streamed,
                     const SoftBellmanOptions& options)
      : streamed_(std::move(streamed)),
        options_(options),
        chain_(streamed_->game, streamed_->analysis, streamed_->pattern) {
    chain_.set_threads(options.threads);
  }

  // `warm` (may be null) seeds the iteration: its value, or, where the chain
  // still holds its policy, that policy's value under this reward.
  // evaluation_budget > 0: a trial of a multiplier search, whose Newton
  // evaluations may take that many BiCGSTAB iterations; one that needs more
  // evaluates a policy too long to be the answer, and the trial ends as
  // diverged (no restart).
  StreamedSolution Solve(std::shared_ptr<const FactoredReward> reward, double weight, double shift,
                         const StreamedSolution* warm, int max_newton_steps = -1,
                         int evaluation_budget = 0);

 private:
  // V of the policy of `warm` under `reward` into `value`: a Newton
  // evaluation whose gain comes from warm's summaries instead of a backup.
  // From the solution of a nearby program (the last CCP iteration's, a
  // multiplier search's last trial) it starts closer than warm's value: on
  // four_agent_4x4 the first 15 CCP iterations took 49 Newton steps instead
  // of 56, and the initial guess's search 17 s instead of 24 s. False (value
  // untouched) where the chain no longer holds warm's policy or the
  // evaluation fails; `budget` > 0: at most that many BiCGSTAB iterations.
  bool EvaluateWarm(const FactoredReward& reward, double weight, double step,
                    const StreamedSolution& warm, int budget, std::vector<double>& value);
  // One soft backup of `value` into `backup`, with each slot's one-step gain
  // of the softmax policy; fills the chain, and the summaries if
  // `summarize` (only a solve's last backup needs them).
  void Backup(const FactoredReward& reward, double weight, double step,
              const std::vector<double>& value, std::vector<double>& backup, Eigen::VectorXd& gain,
              bool summarize);
  // The summaries of the policy of `value` alone (the chain holds it).
  void SummarizeOnly(const FactoredReward& reward, double weight, double step,
                     const std::vector<double>& value);
  // The value of the policy uniform over each slot's joint classes; false
  // when it is not finite within the divergence bound.
  bool UniformValue(const FactoredReward& reward, double weight, double step,
                    Eigen::VectorXd& value);

  std::shared_ptr<const StreamedGame> streamed_;
  SoftBellmanOptions options_;
  TransientChainSolver chain_;
  std::vector<double> summary_;
  // The policy the chain's rows hold (StreamedSolution::chain_stamp): one
  // more at every fill.
  long long rows_stamp_ = 0;
};

// The one-step gains sum_c pi(c | s_j) (c(j, c) - w log pi(c | s_j)) of the
// policy that `solution` summarizes, under `reward` (its own or another
// program's) with its step and entropy weight: the right-hand side of that
// policy's evaluation (StreamedSoftSolver's warm start). `threads` as
// SoftBellmanOptions::threads.
std::vector<double> SummarizedGains(const StreamedGame& streamed, const StreamedSolution& solution,
                                    const FactoredReward& reward, double step, double weight,
                                    int threads);

// The reward of the CCP subproblem linearized at the class-level local
// occupancies `local` (LocalClassOccupancies).
std::shared_ptr<const FactoredReward> LinearizedStreamedReward(
    const StreamedGame& streamed, const std::vector<std::vector<double>>& local,
    const CcpOptions& options);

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
