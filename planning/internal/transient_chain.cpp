#include "planning/internal/transient_chain.h"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "planning/internal/parallel.h"
#include "planning/transition_kernel.h"

namespace hush::internal {
namespace {

// Chains up to this size are solved with a (reused) LU factorization.
constexpr long long kDirectLimit = 6000;

}  // namespace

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

  // Value index of every (row j, column slot) entry, in kernel successor order.
  auto index_of = [&](long long row, long long col) {
    const int* inner = system_.innerIndexPtr();
    const int begin = system_.outerIndexPtr()[col];
    const int end = system_.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, row) - inner);
  };
  diagonal_.resize(n_);
  row_start_.assign(1, 0);
  for (long long j = 0; j < n_; ++j) {
    diagonal_[j] = index_of(j, j);
    kernel.Bind(analysis.transient[j]);
    for (int next : kernel.successors()) {
      const int slot = analysis.transient_slot[next];
      position_.push_back(slot >= 0 ? index_of(j, slot) : -1);
    }
    row_start_.push_back(static_cast<int>(position_.size()));
  }
}

TransientChainSolver::~TransientChainSolver() = default;

void TransientChainSolver::SetPolicy(const PolicyRowFn& policy, int threads) {
  double* values = system_.valuePtr();
  std::fill(values, values + system_.nonZeros(), 0.0);
  for (long long j = 0; j < n_; ++j) values[diagonal_[j]] = 1.0;
  // Each (row, column) has its own value index, so rows never share an entry
  // and the threads write without a lock.
  ParallelFor(n_, threads, 256, [&](long long begin, long long end) {
    TransitionKernel kernel(game_);
    std::vector<double> row(game_.num_joint_actions());
    std::vector<double> next;
    for (long long j = begin; j < end; ++j) {
      policy(analysis_.transient[j], row);
      kernel.Bind(analysis_.transient[j]);
      next.resize(kernel.num_successors());
      kernel.PushForward(row, next);
      for (int k = 0; k < kernel.num_successors(); ++k) {
        const int index = position_[row_start_[j] + k];
        if (index >= 0) values[index] -= next[k];
      }
    }
  });
  lu_current_ = false;
}

void TransientChainSolver::Factorize() {
  if (!lu_) {
    lu_ = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<double>>>();
    lu_->analyzePattern(system_);
  }
  lu_->factorize(system_);
  if (lu_->info() != Eigen::Success) {
    std::fprintf(stderr, "hush: internal error: transient chain system is singular\n");
    std::abort();
  }
  lu_current_ = true;
  ++factorizations_;
}

void TransientChainSolver::Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                 double tolerance) {
  if (z.size() != n_ || !z.allFinite()) z = Eigen::VectorXd::Zero(n_);
  if (n_ > kDirectLimit) {
    // Fill-in makes an LU of a large chain cost more memory and time than
    // Krylov iterations: BiCGSTAB with a Jacobi preconditioner, warm-started.
    Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::DiagonalPreconditioner<double>> solver;
    solver.setTolerance(std::max(tolerance, 1e-14));
    solver.setMaxIterations(100000);
    const Eigen::SparseMatrix<double> transposed =
        transpose ? Eigen::SparseMatrix<double>(system_.transpose()) : Eigen::SparseMatrix<double>();
    solver.compute(transpose ? transposed : system_);
    z = solver.solveWithGuess(b, z);
    return;
  }
  auto apply = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return transpose ? Eigen::VectorXd(system_.transpose() * v) : Eigen::VectorXd(system_ * v);
  };
  auto precondition = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
    return transpose ? Eigen::VectorXd(lu_->transpose().solve(r)) : Eigen::VectorXd(lu_->solve(r));
  };
  if (!lu_) Factorize();

  // Iterative refinement with the (possibly older) LU as approximate inverse.
  // A fresh LU costs as much as many refinement rounds on large chains, so it
  // is refreshed only when the rounds still needed at the observed rate exceed
  // a budget that grows with the chain (fill-in grows faster than the rounds'
  // cost). The budget depends on the size only, never on timings, so results
  // are the same on every run.
  const int budget = static_cast<int>(std::clamp<long long>(n_ / 50, 8, 400));
  double previous = std::numeric_limits<double>::infinity();
  int rounds_here = 0;
  for (int round = 0;; ++round) {
    const Eigen::VectorXd step = precondition(b - apply(z));
    z += step;
    ++rounds_here;
    double size = step.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(size)) {
      z.setZero();  // a stale factorization sent the iterate off: start over
      size = std::numeric_limits<double>::infinity();
    }
    const double scale = std::max(1.0, z.lpNorm<Eigen::Infinity>());
    const double goal = std::max(tolerance, 1e-14) * scale;
    if (size <= goal) return;
    const double rate = size / previous;
    const double needed = rate < 1.0 ? std::log(goal / size) / std::log(rate) : 1e9;
    const bool slow = rounds_here + needed > budget;
    if (slow) {
      if (lu_current_) {
        if (round >= 2 * budget) return;  // at the rounding floor
      } else {
        Factorize();
        previous = std::numeric_limits<double>::infinity();
        rounds_here = 0;
        continue;
      }
    }
    previous = size;
  }
}

std::vector<double> TransientChainSolver::Visits() {
  std::vector<double> visits(n_, 0.0);
  if (n_ == 0 || !analysis_.IsTransient(game_.initial_state())) return visits;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_);
  rhs[analysis_.transient_slot[game_.initial_state()]] = 1.0;
  Eigen::VectorXd y = rhs;
  Solve(/*transpose=*/true, rhs, y, 1e-12);
  for (long long j = 0; j < n_; ++j) visits[j] = y[j];
  return visits;
}

}  // namespace hush::internal
