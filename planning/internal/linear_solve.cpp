#include "planning/internal/linear_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <cstdio>
#include <cstdlib>

namespace hush::internal {
namespace {

Eigen::VectorXd SolveDirect(const Eigen::SparseMatrix<double>& system, const Eigen::VectorXd& b) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(system);
  if (lu.info() != Eigen::Success) {
    std::fprintf(stderr, "hush: internal error: transient chain system is singular\n");
    std::abort();
  }
  return lu.solve(b);
}

}  // namespace

void SolveTransient(const SparseRowMatrix& p, bool transpose, const Eigen::VectorXd& b,
                    Eigen::VectorXd& z) {
  const Eigen::Index n = p.rows();
  Eigen::SparseMatrix<double> system(n, n);
  system.setIdentity();
  if (transpose) {
    system -= Eigen::SparseMatrix<double>(p.transpose());
  } else {
    system -= Eigen::SparseMatrix<double>(p);
  }
  system.makeCompressed();
  if (n <= 6000) {
    z = SolveDirect(system, b);
    return;
  }
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::IncompleteLUT<double>> solver;
  solver.preconditioner().setDroptol(1e-4);
  solver.setTolerance(1e-15);
  solver.setMaxIterations(20000);
  solver.compute(system);
  if (z.size() != n) z = b;
  z = solver.solveWithGuess(b, z);
  if (solver.info() != Eigen::Success) {
    // Fall back on the direct factorization rather than returning a poor answer.
    z = SolveDirect(system, b);
  }
}

}  // namespace hush::internal
