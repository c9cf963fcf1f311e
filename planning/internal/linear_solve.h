// Sparse linear solves for transient Markov chains: (I - P) z = b or its
// transpose, where P is substochastic on the transient states.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace hush::internal {

using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Solves (I - P) z = b (transpose = false) or (I - P)^T z = b (transpose = true).
// Direct LU for small systems, BiCGSTAB warm-started from `z` otherwise. Aborts
// if the system is singular (a policy that never leaves a transient set).
void SolveTransient(const SparseRowMatrix& p, bool transpose, const Eigen::VectorXd& b,
                    Eigen::VectorXd& z);

}  // namespace hush::internal
