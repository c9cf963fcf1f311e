// Synthesis of the minimum-dependency policy pi_MD by the convex-concave
// procedure (paper section 8, appendix D): maximize
//   reach_weight * v - length_weight * l - correlation_weight * C-bar
// by linearizing sum_i H(X-bar^i) at the last iterate. Each subproblem is the
// KL-regularized program with prior rho_k(a|s) = prod_i pi_i^k(a^i | s^i)
// (DESIGN.md), solved exactly by soft value iteration (fast) or by Ipopt
// (reference). The initial guess maximizes v - 0.1 l + 0.1 H(X) s.t. l <= 20.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/ipopt_program.h"
#include "planning/occupancy.h"
#include "planning/policy.h"
#include "planning/soft_bellman.h"
#include "planning/transient_program.h"

namespace hush {

enum class SubproblemSolver { kFast, kIpopt };
const char* ToString(SubproblemSolver solver);

// How the fast solver holds what it knows per (transient state, joint
// action). Dense: arrays over every pair (the reward, the policy, the
// tables); streamed: the large-game path of internal/streamed_ccp.h, which
// holds O(|S|) per program, solves on joint action classes (duplicate local
// actions merged, ActionClasses) and regenerates a policy when it is needed.
// Both solve the same programs; their figures agree to rounding, not bit for
// bit, so the default keeps the paper's worlds (at most 727,000 pairs) dense.
enum class CcpLayout {
  kAuto,  // streamed on a large game (IsLargeGame, transient_program.h), else dense
  kDense,
  kStreamed,  // the fast solver only; Ipopt is always dense
};

struct InitialGuessOptions {
  double reach_weight = 1.0;    // weight of v
  double length_weight = 0.1;   // weight of l (per step)
  double entropy_weight = 0.1;  // weight of H(X) (policy + transition entropy), nats
  double max_length = 20.0;     // cap on l (steps, including the end step)
};

struct CcpOptions {
  double reach_weight = 1.0;         // weight of v
  double length_weight = 0.01;       // delta, per step
  double correlation_weight = 0.4;   // beta, per nat of C-bar
  int iterations = 100;              // CCP iterations after the initial guess
  std::optional<double> max_length;  // optional cap on l in every subproblem (steps)
  InitialGuessOptions initial_guess;
  SubproblemSolver solver = SubproblemSolver::kFast;
  CcpLayout layout = CcpLayout::kAuto;
  SoftBellmanOptions soft;
  IpoptOptions ipopt;
};

// One row of the per-iteration trace (iteration 0 is the initial guess).
struct CcpIterate {
  int iteration = 0;
  double objective = 0.0;                // reach_weight v - delta l - beta C-bar
  double subproblem_objective = 0.0;     // objective of the linearized program
  double total_correlation_bound = 0.0;  // C-bar
  double reach_avoid = 0.0;              // v_full
  double expected_length = 0.0;          // l_full
  double length_multiplier = 0.0;        // Lagrange multiplier of the length cap (0: slack)
  SolveStatus status = SolveStatus::kConverged;
  std::string message;
  int solver_iterations = 0;
  double seconds = 0.0;
};

namespace internal {
struct StreamedPolicy;
}

struct MinDependencyResult {
  bool ok = false;  // false: a subproblem failed (see trace and failure)
  std::string failure;
  std::vector<double> policy;  // dense pi over transient slots (j * |A| + a); empty if streamed
  std::shared_ptr<const internal::StreamedPolicy> streamed;  // the streamed path's pi
  std::vector<double> visits;                                // y_j of transient slots
  PolicyMetrics metrics;
  std::vector<CcpIterate> trace;
  double seconds = 0.0;
};

// Whether `options` runs the streamed path on `game` (CcpLayout).
bool UsesStreamedLayout(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                        const CcpOptions& options);

// pi_MD of a result as a sparse policy over joint actions (rows of the
// transient states), from either path. Empty when !result.ok.
Policy MinDependencyPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const MinDependencyResult& result, int threads = 0);

// Solves max c x + w H s.t. flow and optionally l <= cap, for either solver;
// with the fast solver the cap is enforced by its Lagrange multiplier, found
// by a safeguarded secant search (Illinois) on l(lambda) = cap.
ProgramSolution SolveCappedProgram(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                   const TransientTables& tables, std::span<const double> reward,
                                   double weight, std::optional<double> max_length,
                                   SubproblemSolver solver, const ProgramSolution* warm,
                                   const CcpOptions& options, double* multiplier,
                                   SoftBellmanSolver* soft_solver = nullptr);

// The entropy-regularized initial guess.
ProgramSolution SolveInitialGuess(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                  const TransientTables& tables, const CcpOptions& options,
                                  double* multiplier = nullptr,
                                  SoftBellmanSolver* soft_solver = nullptr);

// Reward c(j, a) of the CCP subproblem linearized at (policy, visits).
std::vector<double> LinearizedReward(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables,
                                     const std::vector<double>& policy,
                                     const std::vector<double>& visits, const CcpOptions& options);
// The same from the local occupancies x_i of the linearization point
// (LocalOccupancies layout).
std::vector<double> LinearizedReward(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                     const TransientTables& tables,
                                     const std::vector<std::vector<double>>& local,
                                     const CcpOptions& options);

// Metrics of a dense policy with known transient visits.
PolicyMetrics EvaluateDense(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                            const std::vector<double>& policy, const std::vector<double>& visits);

// Runs the initial guess and `options.iterations` CCP iterations. `progress`
// (may be empty) is called after every iteration.
MinDependencyResult SynthesizeMinDependency(
    const MarkovGame& game, const ReachAvoidAnalysis& analysis, const TransientTables& tables,
    const CcpOptions& options = {},
    const std::function<void(const CcpIterate&)>& progress = nullptr);

// The CCP from a given start (its policy and transient visits; trace row 0).
MinDependencyResult SynthesizeMinDependencyFrom(
    const MarkovGame& game, const ReachAvoidAnalysis& analysis, const TransientTables& tables,
    const CcpOptions& options, ProgramSolution start,
    const std::function<void(const CcpIterate&)>& progress = nullptr);

}  // namespace hush
