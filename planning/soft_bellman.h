// Exact solution of the entropy-regularized occupancy programs of
// transient_program.h by soft value iteration in Newton form (soft policy
// iteration): V(s) = w log sum_a exp(Q(s,a) / w), Q(s,a) = c(s,a) + E[V(s')],
// pi = softmax(Q / w). With w = 0 it is the hard Bellman equation (max).
// The fast path of the CCP (DESIGN.md); the Ipopt path is its reference.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "planning/markov_game.h"
#include "planning/reach_avoid.h"

namespace hush {

enum class SolveStatus { kConverged, kDiverged, kIterationLimit, kSolverFailure };
const char* ToString(SolveStatus status);

// The solution of one occupancy program, from either solver.
struct ProgramSolution {
  SolveStatus status = SolveStatus::kSolverFailure;
  std::vector<double> policy;  // pi(a | s_j), layout j * |A| + a over transient slots
  std::vector<double> visits;  // y_j = sum_a x(j, a), expected visits of transient slot j
  std::vector<double> value;   // soft value V(s_j) (soft path only)
  double objective = 0.0;      // program objective at the returned policy
  int iterations = 0;          // Newton steps (soft) or Ipopt iterations
  double seconds = 0.0;
  std::string message;
};

struct SoftBellmanOptions {
  // max |TV - V| relative to max(1, |V(s0)|); the objective error is at most
  // this times the expected length, so 1e-11 keeps it below 1e-9 for l < 100.
  double residual_tolerance = 1e-11;
  int max_newton_steps = 200;
  double divergence_value = 1e9;  // |V| above this: the program is unbounded
  int threads = 0;                // 0: all hardware threads
};

namespace internal {
class TransientChainSolver;
}

// Solves a sequence of programs on one game, keeping the chain's sparsity
// pattern and factorization between them (the CCP solves 100+ in a row).
class SoftBellmanSolver {
 public:
  SoftBellmanSolver(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                    const SoftBellmanOptions& options = {});
  ~SoftBellmanSolver();
  // reward: c(j, a) over transient slots; weight: w > 0; warm_value (per
  // transient slot) seeds the iteration; max_newton_steps >= 0 overrides the
  // option of that name.
  ProgramSolution Solve(std::span<const double> reward, double weight,
                        const std::vector<double>* warm_value, int max_newton_steps = -1);
  const SoftBellmanOptions& options() const { return options_; }

 private:
  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  SoftBellmanOptions options_;
  std::unique_ptr<internal::TransientChainSolver> chain_;
};

// One program with a solver of its own.
// reward: c(j, a) over transient slots; weight: w >= 0. warm_value (per
// transient slot) seeds the iteration, e.g. from the previous CCP iteration.
ProgramSolution SolveSoftBellman(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                 std::span<const double> reward, double weight,
                                 const std::vector<double>* warm_value,
                                 const SoftBellmanOptions& options = {});

}  // namespace hush
