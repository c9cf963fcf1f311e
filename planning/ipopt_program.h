// The occupancy programs of transient_program.h solved as generic NLPs by
// Ipopt (the reference path): variables x(s, a) >= 0 and, when the entropy
// weight is positive, y_s = sum_a x(s, a) tied by equality rows, so that the
// entropy x log(y / x) is in perspective form and the Hessian stays sparse
// (2x2 per term). Optional cap on the expected length.
#pragma once

#include <optional>
#include <span>

#include "planning/soft_bellman.h"
#include "planning/transient_program.h"

namespace hush {

struct IpoptOptions {
  double tolerance = 1e-9;    // Ipopt `tol`
  int max_iterations = 3000;  // Ipopt `max_iter`
  int print_level = 0;        // Ipopt `print_level`
  bool warm_start = true;     // warm_start_init_point from `warm` when given
};

// Solves max sum c x + w sum x log(y/x) s.t. the flow constraints, and, when
// max_length is set, sum x * step_length <= max_length. `warm` (a previous
// solution of a program of the same game) gives the initial point. Safe to
// call from several threads: the solves run one at a time (Debian's MUMPS is
// not thread-safe).
ProgramSolution SolveWithIpopt(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const TransientTables& tables, std::span<const double> reward,
                               double weight, std::optional<double> max_length,
                               const ProgramSolution* warm, const IpoptOptions& options = {});

}  // namespace hush
