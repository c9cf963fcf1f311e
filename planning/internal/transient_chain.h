// The chain P_pi a policy induces on the transient joint states, and linear
// solves with I - P_pi: the one place that assembles it (occupancy measures,
// Newton steps of soft value iteration). The sparsity pattern (all transient
// neighbours) is fixed per game, so it is built once; the LU factorization is
// reused across policies as the approximate inverse of iterative refinement
// and refreshed only when that costs less than refining on. Corrections are
// driven to ~1e-14 relative.
#pragma once

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <memory>
#include <vector>

#include "planning/internal/linear_solve.h"
#include "planning/occupancy.h"

namespace hush::internal {

class TransientChainSolver {
 public:
  TransientChainSolver(const MarkovGame& game, const ReachAvoidAnalysis& analysis);
  ~TransientChainSolver();

  // Fills P_pi for `policy` (called from `threads` threads).
  void SetPolicy(const PolicyRowFn& policy, int threads);
  // Solves (I - P) z = b, or (I - P)^T z = b when transpose; z is the warm
  // start. Stops when the last correction is below tolerance * max(1, |z|)
  // (never below 1e-14: the rounding floor).
  void Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
             double tolerance = 1e-14);
  // Expected visits of the transient slots: (I - P)^T y = e_{s0}.
  std::vector<double> Visits();

  int factorizations() const { return factorizations_; }

 private:
  void Factorize();

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  long long n_ = 0;
  Eigen::SparseMatrix<double> system_;  // I - P, column major, fixed pattern
  std::vector<int> diagonal_;           // value index of (j, j)
  std::vector<int> row_start_;          // per slot: first entry in `position_`
  std::vector<int> position_;           // per (slot, kernel successor): value index or -1
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> lu_;
  bool lu_current_ = false;
  int factorizations_ = 0;
};

}  // namespace hush::internal
