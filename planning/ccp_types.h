// The options, trace and result of the CCP (ccp.h), apart from its
// functions, so that both of its layouts (ccp.cpp, internal/streamed_ccp)
// build on them.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/ipopt_program.h"
#include "planning/occupancy.h"
#include "planning/soft_bellman.h"

namespace hush {

enum class SubproblemSolver { kFast, kIpopt };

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
  // A progress row only, never in a trace: one solve of the multiplier search
  // of the streamed path's initial guess ended (its other fields are unset).
  bool trial = false;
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

}  // namespace hush
