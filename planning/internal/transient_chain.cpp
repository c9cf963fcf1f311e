#include "planning/internal/transient_chain.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "planning/internal/parallel.h"
#include "planning/transition_kernel.h"

namespace hush::internal {

TransientChainSolver::TransientChainSolver(const MarkovGame& game,
                                           const ReachAvoidAnalysis& analysis)
    : game_(game), analysis_(analysis), n_(static_cast<long long>(analysis.transient.size())) {
  // Pattern: the diagonal and every transient neighbour of each transient state.
  std::vector<Eigen::Triplet<double>> pattern;
  TransitionKernel kernel(game);
  for (long long j = 0; j < n_; ++j) {
    pattern.emplace_back(j, j, 1.0);
    kernel.Bind(analysis.transient[j]);
    for (int next : kernel.successors()) {
      const int slot = analysis.transient_slot[next];
      if (slot >= 0) pattern.emplace_back(j, slot, 1.0);
    }
  }
  system_.resize(n_, n_);
  system_.setFromTriplets(pattern.begin(), pattern.end());
  system_.makeCompressed();

  // The transpose has the same arrays, read column major.
  transposed_ = system_.transpose();
  transposed_.makeCompressed();
  const bool same_arrays =
      transposed_.nonZeros() == system_.nonZeros() &&
      std::equal(system_.outerIndexPtr(), system_.outerIndexPtr() + n_ + 1,
                 transposed_.outerIndexPtr()) &&
      std::equal(system_.innerIndexPtr(), system_.innerIndexPtr() + system_.nonZeros(),
                 transposed_.innerIndexPtr());
  if (!same_arrays) {
    std::fprintf(stderr, "hush: internal error: transposed chain pattern differs\n");
    std::abort();
  }

  // Value index of every (row j, column slot) entry, in kernel successor order.
  auto index_of = [&](long long row, long long col) {
    const int* inner = system_.innerIndexPtr();
    const int begin = system_.outerIndexPtr()[row];
    const int end = system_.outerIndexPtr()[row + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, col) - inner);
  };
  diagonal_.resize(n_);
  row_start_.assign(1, 0);
  locals_.resize(static_cast<size_t>(n_) * game.num_agents());
  for (long long j = 0; j < n_; ++j) {
    diagonal_[j] = index_of(j, j);
    game.DecodeState(analysis.transient[j],
                     std::span<int>(locals_.data() + j * game.num_agents(), game.num_agents()));
    kernel.Bind(analysis.transient[j]);
    for (int next : kernel.successors()) {
      const int slot = analysis.transient_slot[next];
      position_.push_back(slot >= 0 ? index_of(j, slot) : -1);
      successor_slot_.push_back(slot);
    }
    row_start_.push_back(static_cast<int>(position_.size()));
  }
}

TransientChainSolver::~TransientChainSolver() = default;

void TransientChainSolver::SetPolicy(const PolicyRowFn& policy, int threads) {
  ParallelFor(n_, threads, 256, [&](long long begin, long long end) {
    TransitionKernel kernel(game_);
    std::vector<double> row(game_.num_joint_actions());
    std::vector<double> next;
    for (long long j = begin; j < end; ++j) {
      policy(analysis_.transient[j], row);
      kernel.BindLocal(Locals(j));
      SetRow(j, kernel, row, next);
    }
  });
}

void TransientChainSolver::SetRow(long long j, TransitionKernel& kernel,
                                  std::span<const double> policy_row, std::vector<double>& next) {
  // Row j owns a contiguous value range: I - P_pi(s_j, .).
  double* values = system_.valuePtr();
  const int* outer = system_.outerIndexPtr();
  std::fill(values + outer[j], values + outer[j + 1], 0.0);
  values[diagonal_[j]] = 1.0;
  next.resize(kernel.num_successors());
  kernel.PushForward(policy_row, next);
  const int* position = position_.data() + row_start_[j];
  for (int k = 0; k < kernel.num_successors(); ++k) {
    if (position[k] >= 0) values[position[k]] -= next[k];
  }
}

void TransientChainSolver::Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                 double tolerance) {
  if (z.size() != n_ || !z.allFinite()) z = Eigen::VectorXd::Zero(n_);
  if (transpose) {
    std::copy(system_.valuePtr(), system_.valuePtr() + system_.nonZeros(),
              transposed_.valuePtr());
    SolveWith(transposed_, b, z, tolerance);
  } else {
    SolveWith(system_, b, z, tolerance);
  }
}

template <typename Matrix>
void TransientChainSolver::SolveWith(const Matrix& matrix, const Eigen::VectorXd& b,
                                     Eigen::VectorXd& z, double tolerance) {
  // BiCGSTAB with a Jacobi preconditioner, warm-started from z. Measured on
  // the shipped worlds it beats an LU even when the LU is reused across
  // policies (fill-in grows fast with the number of agents).
  Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> solver;
  solver.setTolerance(std::max(tolerance, 1e-14));
  solver.setMaxIterations(static_cast<int>(std::min<long long>(100000, 20 * n_ + 100)));
  solver.compute(matrix);
  const Eigen::VectorXd guess = z;
  z = solver.solveWithGuess(b, guess);
  if (solver.info() == Eigen::Success && z.allFinite()) return;
  // A nearly improper policy can stall the Krylov method: solve directly.
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(Eigen::SparseMatrix<double>(matrix));
  if (lu.info() != Eigen::Success) {
    std::fprintf(stderr, "hush: internal error: transient chain system is singular\n");
    std::abort();
  }
  z = lu.solve(b);
}

std::vector<double> TransientChainSolver::Visits() {
  std::vector<double> visits(n_, 0.0);
  if (n_ == 0 || !analysis_.IsTransient(game_.initial_state())) return visits;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_);
  rhs[analysis_.transient_slot[game_.initial_state()]] = 1.0;
  // Warm start from the last visits: a sequence of policies (Newton steps,
  // CCP iterations) moves them little.
  if (last_visits_.size() != n_) last_visits_ = rhs;
  Solve(/*transpose=*/true, rhs, last_visits_, 1e-12);
  for (long long j = 0; j < n_; ++j) visits[j] = last_visits_[j];
  return visits;
}

}  // namespace hush::internal
