// The baseline joint policy pi_base: maximizes the reach-avoid probability
// under full communication (appendix D). Which optimal policy is returned
// matters a great deal under communication loss, so it is chosen by name:
//  - greedy: the argmax of value iteration, deterministic, and proper (it ends
//    with probability 1). Plainly, the lowest joint action index (agent 0's
//    action most significant; local order right, up, left, down, stay)
//    among those within `tie_tolerance` of the best. Where values tie
//    (deterministic moves: many actions reach with probability 1) that rule
//    can cycle for ever; there, and only there, a state takes the lowest
//    near-optimal action that makes progress towards T instead (settled
//    breadth first from T). Wherever the plain rule leads to T it is kept:
//    on the paper's worlds pi_base is the plain argmax. The default.
//  - lp: the occupancy-measure LP solved by Ipopt's interior-point method, as
//    in the paper. An interior-point solution mixes near-optimal actions; how
//    much depends on the solver tolerance, so its behaviour without
//    communication depends on solver settings.
//  - a policy imported from CSV (policy.h).
#pragma once

#include <functional>
#include <vector>

#include "planning/ipopt_program.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/transient_program.h"

namespace hush {

// Value iteration from 0 (Jacobi sweeps). After `plain_sweeps` (the paper's
// worlds converge well before) every `sweeps_per_jump` sweeps a jump to the
// exact value of a proper greedy policy, where it is higher: a few jumps
// replace thousands of sweeps on slowly mixing chains.
struct ValueIterationOptions {
  double tolerance = 1e-15;         // max change of a value between sweeps
  double policy_tolerance = 1e-12;  // the same, for the sweep right after a jump
  int max_sweeps = 100000;
  int plain_sweeps = 256;    // sweeps before the first jump
  int sweeps_per_jump = 32;  // sweeps between jumps
  int threads = 0;
  // Called after every sweep with its number and the largest change of a
  // value (progress of a large game); may be empty.
  std::function<void(int sweep, double change)> on_sweep;
};

struct MaxReachAvoid {
  std::vector<double> value;   // per transient slot: max reach-avoid probability
  double initial_value = 0.0;  // at the initial state
  int sweeps = 0;              // value-iteration sweeps (jumps included)
};

// Optimal reach-avoid values by value iteration (V = 1 on T, 0 on D').
MaxReachAvoid SolveMaxReachAvoid(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                                 const TransientTables& tables,
                                 const ValueIterationOptions& options = {});

// The greedy baseline from optimal values (see above). Rows on transient
// states; `threads` (0: all) does not change the result.
Policy GreedyBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      const TransientTables& tables, const MaxReachAvoid& values,
                      double tie_tolerance = 1e-12, int threads = 0);

// The LP baseline: Ipopt solution of max v s.t. the flow constraints; the
// policy is x / sum_a x (uniform where sum_a x = 0).
struct LpBaseline {
  Policy policy;
  ProgramSolution solution;  // objective = LP optimum of v
};
LpBaseline SolveLpBaseline(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                           const TransientTables& tables, const IpoptOptions& options = {});

// A dense policy over transient slots (layout j * |A| + a) as a sparse Policy.
Policy PolicyFromDense(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       const std::vector<double>& dense);

}  // namespace hush
