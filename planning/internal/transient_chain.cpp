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

void SuccessorCodes(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                    const TransitionKernel& kernel, std::span<int> codes) {
  const std::span<const int> successors = kernel.successors();
  for (size_t k = 0; k < successors.size(); ++k) {
    const int slot = analysis.transient_slot[successors[k]];
    codes[k] = slot >= 0 ? slot : -2 - successors[k];
  }
  for (int k : kernel.swap_slots()) codes[k] = -2 - (game.num_joint_states() + successors[k]);
}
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

// The code of each successor of the bound state, in kernel order
// (ChainPattern::SuccessorSlots).
std::vector<int> TransientSuccessorSlots(const MarkovGame& game, const TransitionKernel& kernel,
                                         const ReachAvoidAnalysis& analysis) {
  std::vector<int> slots(kernel.num_successors());
  SuccessorCodes(game, analysis, kernel, slots);
  return slots;
}

}  // namespace

ChainPattern::ChainPattern(const MarkovGame& game, const ReachAvoidAnalysis& analysis)
    : n_(static_cast<long long>(analysis.transient.size())), agents_(game.num_agents()) {
  TransitionKernel kernel(game);
  // Sizes first, so that the arrays are allocated once at their size.
  long long successors = 0;
  long long entries = 0;
  for (long long j = 0; j < n_; ++j) {
    kernel.Bind(analysis.transient[j]);
    const std::vector<int> slots = TransientSuccessorSlots(game, kernel, analysis);
    successors += static_cast<long long>(slots.size());
    entries += std::count_if(slots.begin(), slots.end(), [](int slot) { return slot >= 0; });
    entries += std::find(slots.begin(), slots.end(), static_cast<int>(j)) == slots.end() ? 1 : 0;
  }
  row_start_.reserve(n_ + 1);
  row_start_.push_back(0);
  columns_.reserve(entries);
  diagonal_.resize(n_);
  successor_start_.reserve(n_ + 1);
  successor_start_.push_back(0);
  successor_slot_.reserve(successors);
  locals_.resize(static_cast<size_t>(n_) * agents_);
  for (long long j = 0; j < n_; ++j) {
    game.DecodeState(analysis.transient[j],
                     std::span<int>(locals_.data() + j * agents_, static_cast<size_t>(agents_)));
    kernel.Bind(analysis.transient[j]);
    const std::vector<int> slots = TransientSuccessorSlots(game, kernel, analysis);
    successor_slot_.insert(successor_slot_.end(), slots.begin(), slots.end());
    successor_start_.push_back(static_cast<long long>(successor_slot_.size()));
    // The row's columns: the transient successors (ascending) and the diagonal.
    bool diagonal_placed = false;
    for (int slot : slots) {
      if (slot < 0) continue;
      if (!diagonal_placed && slot >= j) {
        diagonal_[j] = static_cast<int>(columns_.size());
        if (slot > j) columns_.push_back(static_cast<int>(j));
        diagonal_placed = true;
      }
      columns_.push_back(slot);
    }
    if (!diagonal_placed) {
      diagonal_[j] = static_cast<int>(columns_.size());
      columns_.push_back(static_cast<int>(j));
    }
    row_start_.push_back(static_cast<int>(columns_.size()));
  }
}

double ChainPattern::bytes() const {
  return 4.0 * static_cast<double>(row_start_.size() + columns_.size() + diagonal_.size() +
                                   successor_slot_.size() + locals_.size()) +
         8.0 * static_cast<double>(successor_start_.size());
}

TransientChainSolver::TransientChainSolver(const MarkovGame& game,
                                           const ReachAvoidAnalysis& analysis)
    : TransientChainSolver(game, analysis, std::make_shared<const ChainPattern>(game, analysis)) {}

TransientChainSolver::TransientChainSolver(const MarkovGame& game,
                                           const ReachAvoidAnalysis& analysis,
                                           std::shared_ptr<const ChainPattern> pattern)
    : game_(game),
      analysis_(analysis),
      pattern_(std::move(pattern)),
      n_(pattern_->size()),
      values_(static_cast<size_t>(pattern_->entries()), 0.0),
      absorption_(n_, 0.0) {
  // The identity until a policy fills the rows.
  for (long long j = 0; j < n_; ++j) values_[pattern_->diagonal(j)] = 1.0;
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
  const int* row_start = pattern_->row_start();
  const int* columns = pattern_->columns();
  double* values = values_.data();
  std::fill(values + row_start[j], values + row_start[j + 1], 0.0);
  values[pattern_->diagonal(j)] = 1.0;
  next.resize(kernel.num_successors());
  kernel.PushForward(policy_row, next);
  // The transient successors come in the order of the row's columns.
  const std::span<const int> slots = pattern_->SuccessorSlots(j);
  int entry = row_start[j];
  double absorbed = 0.0;
  for (int k = 0; k < kernel.num_successors(); ++k) {
    if (slots[k] >= 0) {
      while (columns[entry] != slots[k]) ++entry;
      values[entry] -= next[k];
    } else {
      absorbed += next[k];
    }
  }
  absorption_[j] = absorbed;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> TransientChainSolver::SystemCopy() const {
  return Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
      n_, n_, pattern_->entries(), pattern_->row_start(), pattern_->columns(), values_.data());
}

bool TransientChainSolver::Solve(bool transpose, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                 double tolerance) {
  const int max_iterations = static_cast<int>(std::min<long long>(100000, 20 * n_ + 100));
  if (TrySolve(transpose, b, z, tolerance, max_iterations)) return true;
  // A nearly improper policy can stall the Krylov method: solve directly.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> system = SystemCopy();
  Eigen::SparseMatrix<double> matrix = system;
  if (transpose) matrix = Eigen::SparseMatrix<double>(system.transpose());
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
  const double* values = values_.data();
  inverse_diagonal_.resize(n_);
  for (long long j = 0; j < n_; ++j) {
    const double diagonal = values[pattern_->diagonal(j)];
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
  const int* outer = pattern_->row_start();
  const int* inner = pattern_->columns();
  const double* values = values_.data();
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
  const int* outer = pattern_->row_start();
  const int* inner = pattern_->columns();
  const double* values = values_.data();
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
  const int* outer = pattern_->row_start();
  double* values = values_.data();
  for (long long j = 0; j < n_; ++j) {
    if (reached[j]) continue;
    std::fill(values + outer[j], values + outer[j + 1], 0.0);
    values[pattern_->diagonal(j)] = 1.0;
  }
}

namespace {

// The fewest rows worth a thread of their own in a product with I - P.
constexpr long long kRowsPerThread = 8192;

// The parts of the rows whose transposed products (I - P)^T x are summed
// separately (and so may run on threads of their own): one per
// kRowsPerThread rows, at most 4; a function of the order only.
long long TransposedParts(long long n) { return std::clamp(n / kRowsPerThread, 1LL, 4LL); }

// y (of n entries) = the sum over the rows i in [begin, end) of x[i] times
// row i of I - P: those rows' part of (I - P)^T x.
void MultiplyTransposedRows(const int* outer, const int* inner, const double* values,
                            const double* x, long long begin, long long end, long long n,
                            double* y) {
  std::fill(y, y + n, 0.0);
  for (long long i = begin; i < end; ++i) {
    const double xi = x[i];
    for (int k = outer[i]; k < outer[i + 1]; ++k) y[inner[k]] += values[k] * xi;
  }
}

}  // namespace

template <bool kTransposed>
void TransientChainSolver::Multiply(const double* x, double* y) {
  const int* outer = pattern_->row_start();
  const int* inner = pattern_->columns();
  const double* values = values_.data();
  if constexpr (!kTransposed) {
    // Rows are independent: on threads_ threads, with the same sums.
    ParallelFor(n_, threads_, kRowsPerThread, [&](long long begin, long long end) {
      for (long long i = begin; i < end; ++i) {
        double sum = 0.0;
        for (int k = outer[i]; k < outer[i + 1]; ++k) sum += values[k] * x[inner[k]];
        y[i] = sum;
      }
    });
  } else {
    // Row i adds to every y[column]: each part of the rows adds into its own
    // copy of y, and the copies are summed in part order. The parts depend
    // on n only, so the sums are the same on any number of threads.
    const long long parts = TransposedParts(n_);
    if (parts == 1) return MultiplyTransposedRows(outer, inner, values, x, 0, n_, n_, y);
    partial_.resize(static_cast<size_t>(parts) * n_);
    const long long rows = (n_ + parts - 1) / parts;
    ParallelFor(parts, threads_, 1, [&](long long begin, long long end) {
      for (long long part = begin; part < end; ++part) {
        MultiplyTransposedRows(outer, inner, values, x, part * rows,
                               std::min(n_, (part + 1) * rows), n_, partial_.data() + part * n_);
      }
    });
    const double* partial = partial_.data();
    ParallelFor(n_, threads_, kRowsPerThread, [&](long long begin, long long end) {
      for (long long c = begin; c < end; ++c) {
        double sum = partial[c];
        for (long long part = 1; part < parts; ++part) sum += partial[part * n_ + c];
        y[c] = sum;
      }
    });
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
