#include "planning/internal/transient_chain.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "planning/internal/parallel_states.h"
#include "planning/transition_kernel.h"

namespace hush::internal {
namespace {

// sum_i a[i] * b[i] in four interleaved partial sums: a fixed order (the
// result does not depend on the machine) that vectorizes and is not bound by
// the latency of one long chain of additions.
double Dot(const double* a, const double* b, long long n) {
  double lane[4] = {0.0, 0.0, 0.0, 0.0};
  long long i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int k = 0; k < 4; ++k) lane[k] += a[i + k] * b[i + k];
  }
  for (; i < n; ++i) lane[0] += a[i] * b[i];
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

// The transient slot of each successor of the bound state, in kernel order:
// -1 for absorbing successors and for swap slots (the step ends in a
// collision there, whatever the successor).
std::vector<int> TransientSuccessorSlots(const TransitionKernel& kernel,
                                         const ReachAvoidAnalysis& analysis) {
  std::vector<int> slots(kernel.num_successors());
  for (int k = 0; k < kernel.num_successors(); ++k) {
    slots[k] = analysis.transient_slot[kernel.successors()[k]];
  }
  for (int k : kernel.swap_slots()) slots[k] = -1;
  return slots;
}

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
    const std::vector<int> slots = TransientSuccessorSlots(kernel, analysis);
    for (int slot : slots) {
      if (slot >= 0) pattern.emplace_back(j, slot, 1.0);
    }
  }
  system_.resize(n_, n_);
  system_.setFromTriplets(pattern.begin(), pattern.end());
  system_.makeCompressed();

  // Value index of every (row j, column slot) entry, in kernel successor order.
  auto index_of = [&](long long row, long long col) {
    const int* inner = system_.innerIndexPtr();
    const int begin = system_.outerIndexPtr()[row];
    const int end = system_.outerIndexPtr()[row + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, col) - inner);
  };
  diagonal_.resize(n_);
  absorption_.assign(n_, 0.0);
  row_start_.assign(1, 0);
  locals_.resize(static_cast<size_t>(n_) * game.num_agents());
  for (long long j = 0; j < n_; ++j) {
    diagonal_[j] = index_of(j, j);
    game.DecodeState(analysis.transient[j],
                     std::span<int>(locals_.data() + j * game.num_agents(), game.num_agents()));
    kernel.Bind(analysis.transient[j]);
    for (int slot : TransientSuccessorSlots(kernel, analysis)) {
      position_.push_back(slot >= 0 ? index_of(j, slot) : -1);
      successor_slot_.push_back(slot);
    }
    row_start_.push_back(static_cast<int>(position_.size()));
  }
}

TransientChainSolver::~TransientChainSolver() = default;

void TransientChainSolver::SetPolicy(const PolicyRowFn& policy, int threads) {
  ParallelForStates(n_, game_.num_joint_actions(), threads, [&](long long begin, long long end) {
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
  double absorbed = 0.0;
  for (int k = 0; k < kernel.num_successors(); ++k) {
    if (position[k] >= 0) {
      values[position[k]] -= next[k];
    } else {
      absorbed += next[k];
    }
  }
  absorption_[j] = absorbed;
}

bool TransientChainSolver::Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                 double tolerance) {
  const int max_iterations = static_cast<int>(std::min<long long>(100000, 20 * n_ + 100));
  if (TrySolve(transpose, b, z, tolerance, max_iterations)) return true;
  // A nearly improper policy can stall the Krylov method: solve directly.
  Eigen::SparseMatrix<double> matrix = system_;
  if (transpose) matrix = Eigen::SparseMatrix<double>(system_.transpose());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(matrix);
  if (lu.info() != Eigen::Success) return false;
  z = lu.solve(b);
  return lu.info() == Eigen::Success && z.allFinite();
}

bool TransientChainSolver::TrySolve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                    double tolerance, int max_iterations) {
  if (z.size() != n_ || !z.allFinite()) z = Eigen::VectorXd::Zero(n_);
  // BiCGSTAB with a Jacobi preconditioner, warm-started from z. Measured on
  // the shipped worlds it beats an LU even when the LU is reused across
  // policies (fill-in grows fast with the number of agents). A state the
  // policy never leaves (deterministic stay) has a zero diagonal: no scaling.
  const double* values = system_.valuePtr();
  inverse_diagonal_.resize(n_);
  for (long long j = 0; j < n_; ++j) {
    const double diagonal = values[diagonal_[j]];
    inverse_diagonal_[j] = diagonal > 1e-12 ? 1.0 / diagonal : 1.0;
  }
  const bool converged = transpose
                             ? Bicgstab<true>(b, z, std::max(tolerance, 1e-14), max_iterations)
                             : Bicgstab<false>(b, z, std::max(tolerance, 1e-14), max_iterations);
  return converged && z.allFinite();
}

std::vector<char> TransientChainSolver::ReachedFromStart() const {
  std::vector<char> reached(n_, 0);
  const int start = analysis_.transient_slot[game_.initial_state()];
  if (start < 0) return reached;
  // Depth-first over the entries of P that are positive (off the diagonal
  // of I - P they are negative).
  const int* outer = system_.outerIndexPtr();
  const int* inner = system_.innerIndexPtr();
  const double* values = system_.valuePtr();
  std::vector<int> stack = {start};
  reached[start] = 1;
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      if (values[k] < 0.0 && !reached[inner[k]]) {
        reached[inner[k]] = 1;
        stack.push_back(inner[k]);
      }
    }
  }
  return reached;
}

long long TransientChainSolver::NeverEndingSlot() const {
  const std::vector<char> reached = ReachedFromStart();
  // Predecessors among the reached slots, by positive entries of P.
  const int* outer = system_.outerIndexPtr();
  const int* inner = system_.innerIndexPtr();
  const double* values = system_.valuePtr();
  std::vector<int> first(n_ + 1, 0);
  for (long long j = 0; j < n_; ++j) {
    if (!reached[j]) continue;
    for (int k = outer[j]; k < outer[j + 1]; ++k) first[inner[k] + 1] += values[k] < 0.0;
  }
  for (long long j = 0; j < n_; ++j) first[j + 1] += first[j];
  std::vector<int> predecessor(first[n_]);
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (long long j = 0; j < n_; ++j) {
    if (!reached[j]) continue;
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      if (values[k] < 0.0) predecessor[fill[inner[k]]++] = static_cast<int>(j);
    }
  }
  // Backward from the reached slots that enter T u D' in one step.
  std::vector<char> ends(n_, 0);
  std::vector<int> stack;
  for (long long j = 0; j < n_; ++j) {
    if (reached[j] && absorption_[j] > 0.0) {
      ends[j] = 1;
      stack.push_back(static_cast<int>(j));
    }
  }
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    for (int k = first[j]; k < first[j + 1]; ++k) {
      if (!ends[predecessor[k]]) {
        ends[predecessor[k]] = 1;
        stack.push_back(predecessor[k]);
      }
    }
  }
  for (long long j = 0; j < n_; ++j) {
    if (reached[j] && !ends[j]) return j;
  }
  return -1;
}

void TransientChainSolver::IsolateUnreached() {
  const std::vector<char> reached = ReachedFromStart();
  const int* outer = system_.outerIndexPtr();
  double* values = system_.valuePtr();
  for (long long j = 0; j < n_; ++j) {
    if (reached[j]) continue;
    std::fill(values + outer[j], values + outer[j + 1], 0.0);
    values[diagonal_[j]] = 1.0;
  }
}

template <bool kTransposed>
void TransientChainSolver::Multiply(const double* x, double* y) const {
  const int* outer = system_.outerIndexPtr();
  const int* inner = system_.innerIndexPtr();
  const double* values = system_.valuePtr();
  if constexpr (!kTransposed) {
    for (long long i = 0; i < n_; ++i) {
      double sum = 0.0;
      for (int k = outer[i]; k < outer[i + 1]; ++k) sum += values[k] * x[inner[k]];
      y[i] = sum;
    }
  } else {
    std::fill(y, y + n_, 0.0);
    for (long long i = 0; i < n_; ++i) {
      const double xi = x[i];
      for (int k = outer[i]; k < outer[i + 1]; ++k) y[inner[k]] += values[k] * xi;
    }
  }
}

template <bool kTransposed>
bool TransientChainSolver::Bicgstab(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution,
                                    double tolerance, int max_iterations) {
  // Preconditioned BiCGSTAB (van der Vorst 1992) with the vector updates
  // fused into few passes; stops when the recursive residual satisfies
  // |r| <= tolerance |b|.
  const long long n = n_;
  // Sized only: restart() sets r, r0, p and v; y, s, z and t are written
  // before they are read.
  for (std::vector<double>* v : {&r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_}) v->resize(n);
  double* r = r_.data();
  double* r0 = r0_.data();
  double* p = p_.data();
  double* v = v_.data();
  double* s = s_.data();
  double* t = t_.data();
  double* y = y_.data();
  double* z = z_.data();
  const double* b = rhs.data();
  double* x = solution.data();
  const double* inverse_diagonal = inverse_diagonal_.data();
  const double b_norm2 = Dot(b, b, n);
  if (b_norm2 == 0.0) {
    std::fill(x, x + n, 0.0);
    return true;
  }
  const double threshold =
      std::max(tolerance * tolerance * b_norm2, std::numeric_limits<double>::min());
  const double eps2 =
      std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
  auto restart = [&] {
    Multiply<kTransposed>(x, r);
    for (long long i = 0; i < n; ++i) {
      r[i] = b[i] - r[i];
      r0[i] = r[i];
      p[i] = 0.0;
      v[i] = 0.0;
    }
    return Dot(r, r, n);
  };
  double r0_norm2 = restart();
  if (r0_norm2 <= threshold) return true;
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  int restarts = 0;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const double rho_old = rho;
    rho = Dot(r0, r, n);
    if (std::abs(rho) < eps2 * r0_norm2) {
      // r0 has become (nearly) orthogonal to r: restart from the true residual.
      if (++restarts > 8) return false;
      r0_norm2 = restart();
      if (r0_norm2 <= threshold) return true;
      rho = r0_norm2;
      alpha = omega = 1.0;
      continue;
    }
    const double beta = (rho / rho_old) * (alpha / omega);
    for (long long i = 0; i < n; ++i) {
      p[i] = r[i] + beta * (p[i] - omega * v[i]);
      y[i] = inverse_diagonal[i] * p[i];
    }
    Multiply<kTransposed>(y, v);
    const double r0v = Dot(r0, v, n);
    if (r0v == 0.0 || !std::isfinite(r0v)) return false;
    alpha = rho / r0v;
    for (long long i = 0; i < n; ++i) {
      s[i] = r[i] - alpha * v[i];
      z[i] = inverse_diagonal[i] * s[i];
    }
    Multiply<kTransposed>(z, t);
    const double tt = Dot(t, t, n);
    const double ts = Dot(t, s, n);
    omega = tt > 0.0 ? ts / tt : 0.0;
    for (long long i = 0; i < n; ++i) {
      x[i] += alpha * y[i] + omega * z[i];
      r[i] = s[i] - omega * t[i];
    }
    const double r_norm2 = Dot(r, r, n);
    if (r_norm2 <= threshold) return true;
    if (omega == 0.0 || !std::isfinite(r_norm2)) return false;
  }
  return false;
}

std::vector<double> TransientChainSolver::Visits() {
  std::vector<double> visits(n_, 0.0);
  if (n_ == 0 || !analysis_.IsTransient(game_.initial_state())) return visits;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_);
  rhs[analysis_.transient_slot[game_.initial_state()]] = 1.0;
  // Warm start from the last visits: a sequence of policies (Newton steps,
  // CCP iterations) moves them little.
  if (last_visits_.size() != n_) last_visits_ = rhs;
  if (!Solve(/*transpose=*/true, rhs, last_visits_, 1e-12)) {
    // Singular: the policy never ends from some slot. Unless the run reaches
    // one, the visits are those of the chain on the slots it reaches.
    const long long never = NeverEndingSlot();
    if (never >= 0) throw ImproperPolicyError(game_, analysis_.transient[never]);
    IsolateUnreached();
    last_visits_ = rhs;
    if (!Solve(/*transpose=*/true, rhs, last_visits_, 1e-12)) {
      std::fprintf(stderr, "hush: internal error: transient chain system is singular\n");
      std::abort();
    }
  }
  for (long long j = 0; j < n_; ++j) visits[j] = last_visits_[j];
  return visits;
}

std::vector<double> TransientChainSolver::TryVisits(int max_iterations) {
  if (n_ == 0 || !analysis_.IsTransient(game_.initial_state())) return std::vector<double>(n_, 0.0);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_);
  rhs[analysis_.transient_slot[game_.initial_state()]] = 1.0;
  if (last_visits_.size() != n_) last_visits_ = rhs;
  if (!TrySolve(/*transpose=*/true, rhs, last_visits_, 1e-12, max_iterations)) {
    last_visits_ = rhs;  // unusable as the next warm start
    return {};
  }
  return std::vector<double>(last_visits_.data(), last_visits_.data() + n_);
}

}  // namespace hush::internal
