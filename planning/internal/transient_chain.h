// The chain P_pi a policy induces on the transient joint states, and linear
// solves with I - P_pi: the one place that assembles it (occupancy measures,
// Newton steps of soft value iteration). The sparsity pattern (all transient
// neighbours) is fixed per game, so it is built once and only its values
// change with the policy. Solves are warm-started BiCGSTAB (Jacobi
// preconditioner) with a direct LU as the fallback.
#pragma once

#include <Eigen/SparseCore>
#include <memory>
#include <span>
#include <vector>

#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/transition_kernel.h"

namespace hush::internal {

// The most transient slots whose system Solve factors directly (sparse LU)
// when BiCGSTAB stalls. Above it the LU's fill-in costs gigabytes (four agents),
// so callers that can do without a solution give up instead (TrySolve).
inline constexpr long long kDirectSolveLimit = 20000;

// The code of each successor of the state `kernel` is bound to (successors
// included), in kernel order: its transient slot (>= 0), or where the step
// ends: EndCode(s) for an absorbing s, EndCode(|S| + s) for the collided copy
// of s that a swap enters (TransitionKernel::swap_slots).
constexpr int EndCode(int end) { return -2 - end; }
constexpr int EndOfCode(int code) { return -2 - code; }
void SuccessorCodes(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                    const TransitionKernel& kernel, std::span<int> codes);

// What the chain of every policy on one game shares: the sparsity pattern of
// I - P (the diagonal and every transient neighbour of each transient slot,
// columns ascending, which is the kernel's successor order), the transient
// slot of each kernel successor and the local states of each slot. Built
// once per game, directly in compressed rows (a row's transient successors
// come ascending from the kernel, so nothing is sorted); solvers share it.
class ChainPattern {
 public:
  ChainPattern(const MarkovGame& game, const ReachAvoidAnalysis& analysis);

  long long size() const { return n_; }
  long long entries() const { return row_start_[n_]; }
  const int* row_start() const { return row_start_.data(); }
  const int* columns() const { return columns_.data(); }
  int diagonal(long long j) const { return diagonal_[j]; }
  // The code of each successor of slot j (kernel order, SuccessorCodes):
  // its transient slot, or negative where the step ends.
  std::span<const int> SuccessorSlots(long long j) const {
    return {successor_slot_.data() + successor_start_[j],
            successor_slot_.data() + successor_start_[j + 1]};
  }
  // Local states of transient slot j (decoded once: hot loops bind by them).
  std::span<const int> Locals(long long j) const {
    return {locals_.data() + j * agents_, static_cast<size_t>(agents_)};
  }
  // Bytes held.
  double bytes() const;

 private:
  long long n_ = 0;
  long long agents_ = 0;
  std::vector<int> row_start_;              // per slot: first entry of its row in columns_
  std::vector<int> columns_;                // per entry: the transient slot of its column
  std::vector<int> diagonal_;               // per slot: entry index of (j, j)
  std::vector<long long> successor_start_;  // per slot: first kernel successor
  std::vector<int> successor_slot_;         // per (slot, kernel successor): transient slot or -1
  std::vector<int> locals_;                 // per slot: the agents' local states
};

class TransientChainSolver {
 public:
  TransientChainSolver(const MarkovGame& game, const ReachAvoidAnalysis& analysis);
  // A solver on a pattern built before (shared with other solvers).
  TransientChainSolver(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       std::shared_ptr<const ChainPattern> pattern);
  ~TransientChainSolver();

  // The number of transient slots (the order of I - P).
  long long size() const { return n_; }

  // Threads of the products with I - P and its transpose in Solve; 1 by
  // default, 0: all hardware threads. Results do not depend on it.
  void set_threads(int threads) { threads_ = threads; }

  // Fills P_pi for `policy` (called from `threads` threads).
  void SetPolicy(const PolicyRowFn& policy, int threads);
  // Fills row j of P_pi from pi(. | s_j); `kernel` is bound to s_j and `next`
  // is scratch space. Rows are independent: threads may fill different rows.
  void SetRow(long long j, TransitionKernel& kernel, std::span<const double> policy_row,
              std::vector<double>& next);
  // Solves (I - P) z = b, or (I - P)^T z = b when transpose; z is the warm
  // start. Stops at relative residual |r| / |b| <= tolerance (never below
  // 1e-14: the rounding floor). False when I - P is singular (the policy
  // never ends from some transient state): z is then unusable.
  [[nodiscard]] bool Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                           double tolerance = 1e-14);
  // The Krylov part of Solve alone, at most `max_iterations` iterations:
  // false when it has not converged by then (z is then unusable).
  [[nodiscard]] bool TrySolve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                              double tolerance, int max_iterations);
  // The lowest transient slot that P reaches from the initial state and from
  // which it never enters T u D' (a closed class of transient states), or -1
  // when P ends with probability 1. Exact: a graph search on P's support.
  long long NeverEndingSlot() const;
  // The code of each successor of slot j (SuccessorCodes): its transient
  // slot, or negative where the step ends.
  std::span<const int> SuccessorSlots(long long j) const { return pattern_->SuccessorSlots(j); }
  // Local states of transient slot j (decoded once: hot loops bind by them).
  std::span<const int> Locals(long long j) const { return pattern_->Locals(j); }
  const std::shared_ptr<const ChainPattern>& pattern() const { return pattern_; }
  // P_pi(s_j, T u D'), with swap collisions, of the current P.
  double Absorption(long long j) const { return absorption_[j]; }
  // Expected visits of the transient slots: (I - P)^T y = e_{s0}. Throws
  // ImproperPolicyError when P never ends from a slot it reaches.
  std::vector<double> Visits();
  // Visits() for a chain whose policy may not be worth evaluating: at most
  // `max_iterations` of BiCGSTAB, no direct solve; empty when they do not
  // converge (the policy nearly never ends).
  std::vector<double> TryVisits(int max_iterations);

 private:
  // Per slot: 1 for the slots P reaches from the initial state, else 0.
  std::vector<char> ReachedFromStart() const;
  // Makes the rows of the slots P never reaches identity rows: y is 0 there
  // whatever they hold, and cycles among them no longer make I - P singular.
  void IsolateUnreached();
  // y = (I - P) x, or (I - P)^T x when kTransposed.
  template <bool kTransposed>
  void Multiply(const double* x, double* y);
  // Jacobi-preconditioned BiCGSTAB on (I - P) or its transpose, warm-started
  // from `solution`; false on breakdown or at the iteration limit.
  template <bool kTransposed>
  bool Bicgstab(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution, double tolerance,
                int max_iterations);

  // I - P as an Eigen matrix (a copy), for the direct solve.
  Eigen::SparseMatrix<double, Eigen::RowMajor> SystemCopy() const;

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  std::shared_ptr<const ChainPattern> pattern_;
  long long n_ = 0;
  // Values of I - P on the pattern's entries, row major: each row's entries
  // are contiguous, so threads fill rows without sharing cache lines.
  std::vector<double> values_;
  std::vector<double> absorption_;  // per slot: P_pi(s_j, T u D') of the current P
  int threads_ = 1;
  Eigen::VectorXd last_visits_;           // warm start of the next Visits()
  std::vector<double> inverse_diagonal_;  // Jacobi preconditioner of the current P
  // BiCGSTAB work vectors.
  std::vector<double> r_, r0_, p_, v_, s_, t_, y_, z_;
  // The parts' sums of a transposed product (Multiply).
  std::vector<double> partial_;
};

}  // namespace hush::internal
