// The memory the synthesis allocates on a game, estimated from the game's
// dimensions before it is built, so that a game too large for the machine is
// refused at once instead of ending in std::bad_alloc after minutes.
#pragma once

namespace hush {

// Sizes of a game, known or bounded before it is built.
struct GameDimensions {
  double joint_states = 0.0;      // |S|
  double transient_states = 0.0;  // an upper bound on the transient joint states
  double joint_actions = 0.0;     // |A|
  double successors = 0.0;        // mean joint successors of a state (product of neighbour sets)
};

// How the synthesis will run on the game.
struct SynthesisFootprint {
  int ccp_runs = 1;          // CCP runs whose policies are kept (multi-start: every start)
  int threads = 0;           // runs in parallel on this many threads; 0: all hardware threads
  bool capped = false;       // CCP subproblems carry a length cap (the multiplier search)
  bool ipopt = false;        // CCP subproblems solved by Ipopt
  bool lp_baseline = false;  // the baseline LP solved by Ipopt
};

// Bytes at the peak of `hush synthesize` on the game (one point of `hush
// tradeoff` needs the same), counted from what planning/ allocates, with
// D = 8 |S_transient| |A| bytes for one dense state-action array:
//  - tables (target probability, step length, transition entropy): 3 D;
//  - every finished CCP run keeps its policy: 1 D each;
//  - a run in flight: the length-capped program keeps its reward, shifted
//    reward and four iterates (7 D, the entropy start's initial guess and
//    every capped iteration); an uncapped CCP iteration its reward, the last
//    and the next policy (3 D); each also a transient chain (the sparse
//    I - P_pi with its kernel-order index arrays, 40 bytes per entry while
//    it is assembled);
//  - the report: the kept policy copied, its sparse form built from
//    per-state rows (4 D while both exist), alias tables for sampling (2 D);
//  - about 100 bytes per joint state (classes, slots, target and avoid
//    flags, visits, sparse row starts, per-state row vectors);
//  - with Ipopt, a rough allowance of 100 bytes per Jacobian, Hessian and
//    variable entry for its matrices and factorization (fill-in may exceed it).
// That is the dense layout (ccp.h, CcpLayout). A large game (IsLargeGame,
// more than kStreamedPairs transient state-action pairs) with the fast
// solver streams instead and holds no dense array during the CCP: its chain
// pattern and each run's chain (8 bytes per successor entry each), a few
// hundred bytes per transient state for a run in flight, two end values per
// joint state for every run's reward; at the report pi_MD's rows over every
// joint action and their alias tables (20 bytes per state-action pair).
// An upper-ish bound: each phase is counted at its largest (bench/RESULTS.md
// compares it with measured peaks). The constrained search (--min-reach)
// keeps a second multi-start result, which is not counted.
double EstimatePeakBytes(const GameDimensions& game, const SynthesisFootprint& synthesis);

// The memory the synthesis may use by default: 3/4 of the physical memory,
// or of the cgroup's memory limit when that is lower (bytes).
double DefaultMemoryLimit();

}  // namespace hush
