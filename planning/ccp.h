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

#include "planning/ccp_types.h"
#include "planning/policy.h"
#include "planning/transient_program.h"

namespace hush {

const char* ToString(SubproblemSolver solver);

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
