#include "planning/internal/streamed_ccp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "base/random.h"
#include "planning/internal/capped_search.h"
#include "planning/internal/fast_math.h"
#include "planning/internal/parallel_states.h"
#include "planning/transition_kernel.h"

namespace hush::internal {
namespace {

// The layout of one slot's summary in StreamedSolution::summary.
enum SummaryEntry { kEntropy = 0, kTarget = 1, kAbsorbed = 2, kAgentEntries = 3 };
// After kAgentEntries: each agent's class marginals (Count(i, s^i) entries),
// then each agent's end-action mass by the neighbour digit of its next local
// state (|Neighbours(s^i)| entries).

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The soft maximum of q[0..count): on exit q holds softmax(q / weight);
// returns weight * log sum exp(q / weight) and sets `mean_q` to sum pi q.
// Sums run in four interleaved lanes (a fixed order: one long chain of
// additions would bound the loop by their latency). Cloned for AVX2
// (chosen at load time): the exp loop is the hot spot.
__attribute__((target_clones("avx2", "default"))) double SoftmaxClasses(double* q, int count,
                                                                        double weight,
                                                                        double& mean_q) {
  constexpr double kLowest = -std::numeric_limits<double>::infinity();
  Double4 top4 = Double4{} + kLowest;
  int a = 0;
  for (; a + 4 <= count; a += 4) {
    Double4 x;
    std::memcpy(&x, q + a, sizeof x);
    top4 = x > top4 ? x : top4;
  }
  double top = std::max(std::max(top4[0], top4[1]), std::max(top4[2], top4[3]));
  for (; a < count; ++a) top = std::max(top, q[a]);
  const double inverse_weight = 1.0 / weight;
  // Two sets of accumulators: the additions of one are not waiting on the other's.
  Double4 sum = Double4{}, sum2 = Double4{};
  Double4 weighted = Double4{}, weighted2 = Double4{};
  int b = 0;
  for (; b + 8 <= count; b += 8) {
    Double4 x, y;
    std::memcpy(&x, q + b, sizeof x);
    std::memcpy(&y, q + b + 4, sizeof y);
    Double4 e, f;
    ExpNonPositive4((x - top) * inverse_weight, e);
    ExpNonPositive4((y - top) * inverse_weight, f);
    sum += e;
    sum2 += f;
    weighted += e * x;
    weighted2 += f * y;
    std::memcpy(q + b, &e, sizeof e);
    std::memcpy(q + b + 4, &f, sizeof f);
  }
  sum += sum2;
  weighted += weighted2;
  for (; b + 4 <= count; b += 4) {
    Double4 x;
    std::memcpy(&x, q + b, sizeof x);
    Double4 e;
    ExpNonPositive4((x - top) * inverse_weight, e);
    sum += e;
    weighted += e * x;
    std::memcpy(q + b, &e, sizeof e);
  }
  for (; b < count; ++b) {
    const double e = ExpNonPositive((q[b] - top) * inverse_weight);
    sum[0] += e;
    weighted[0] += e * q[b];
    q[b] = e;
  }
  const double total = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  const double inverse = 1.0 / total;
  for (int c = 0; c < count; ++c) q[c] *= inverse;
  mean_q = ((weighted[0] + weighted[1]) + (weighted[2] + weighted[3])) * inverse;
  return top + weight * std::log(total);
}

// Per thread: a kernel over the game's classes and the rows of one slot.
struct SlotScratch {
  TransitionKernel kernel;
  std::vector<double> successor_values;
  std::vector<double> q;        // Q, then the policy, over the slot's joint classes
  std::vector<double> next;     // the policy pushed forward onto the successors
  std::vector<double> reduced;  // AddMarginals' buffer
  SlotScratch(const MarkovGame& game, const ActionClasses& classes) : kernel(game, &classes) {}
};

// Sums a tensor of dims[0..agents) (mixed radix, agent 0 most significant)
// over every axis but each agent's: out[i][c] += sum of the entries whose
// digit i is c. From the last axis: its marginal is a sum of rows, and the
// row sums are the tensor without that axis (kept in `buffer`).
void AddMarginals(const double* tensor, int agents, const int* dims, double* const* out,
                  std::vector<double>& buffer) {
  int size = 1;
  for (int i = 0; i < agents; ++i) size *= dims[i];
  buffer.resize(std::max(1, size / std::max(1, dims[agents - 1])));
  const double* t = tensor;
  for (int i = agents - 1; i >= 0; --i) {
    const int width = dims[i];
    const int rows = size / width;
    double* marginal = out[i];
    for (int r = 0; r < rows; ++r) {
      const double* row = t + static_cast<size_t>(r) * width;
      for (int c = 0; c < width; ++c) marginal[c] += row[c];
    }
    if (i == 0) break;
    // Row sums, in place after the first axis (row r's sum lands at r, which
    // no later row reads).
    double* reduced = buffer.data();
    for (int r = 0; r < rows; ++r) {
      const double* row = t + static_cast<size_t>(r) * width;
      double sum = 0.0;
      for (int c = 0; c < width; ++c) sum += row[c];
      reduced[r] = sum;
    }
    t = reduced;
    size = rows;
  }
}

// V on the transient slots and t + step at the ends, in one array indexed by
// a successor's code (SuccessorCodes): the value after a successor is one
// load, with no branch on its kind.
class SuccessorValueTable {
 public:
  void Fill(const FactoredReward& reward, double step, std::span<const double> value) {
    // Code -2 - e (end e) at offset - 2 - e, code j >= 0 at offset + j.
    const long long ends = static_cast<long long>(reward.end.size());
    offset_ = ends + 2;
    table_.resize(offset_ + value.size());
    for (long long e = 0; e < ends; ++e) table_[offset_ - 2 - e] = reward.end[e] + step;
    table_[offset_ - 1] = 0.0;  // no code is -1
    std::copy(value.begin(), value.end(), table_.begin() + offset_);
  }
  // The value after the successor of code `code` is at()[code].
  const double* at() const { return table_.data() + offset_; }

 private:
  std::vector<double> table_;
  long long offset_ = 0;
};

// w[k] = value[codes[k]] for k < count.
void Gather(const int* codes, int count, const double* value, double* w) {
  for (int k = 0; k < count; ++k) w[k] = value[codes[k]];
}

// Q(j, c) of every joint class of slot j (local states `locals`) into
// scratch.q: the pull-back of the successor values (`after`: V on transient
// successors, t + step where the step ends, by their codes) plus step and
// the agents' u_i. The kernel must be bound to s_j.
void ClassValues(const MarkovGame& game, const ActionClasses& classes, const FactoredReward& reward,
                 double step, const SuccessorValueTable& after, std::span<const int> locals,
                 std::span<const int> codes, SlotScratch& scratch) {
  TransitionKernel& kernel = scratch.kernel;
  std::vector<double>& w = scratch.successor_values;
  w.resize(codes.size());
  Gather(codes.data(), static_cast<int>(codes.size()), after.at(), w.data());
  scratch.q.resize(kernel.num_actions());
  kernel.PullBack(w, scratch.q);
  // step + sum_i u_i(c_i): for each class of the leading agents (an
  // odometer keeping their partial sums), the last agent's classes in a row.
  const int agents = game.num_agents();
  const double* u[16];
  int count[16];
  int digit[16];
  double partial[17];
  partial[0] = step;
  for (int i = 0; i < agents; ++i) {
    u[i] = reward.local[i].data() + classes.Offset(i, locals[i]);
    count[i] = kernel.local_actions(i);
    digit[i] = 0;
    if (i + 1 < agents) partial[i + 1] = partial[i] + u[i][0];
  }
  const int last = agents - 1;
  const double* u_last = u[last];
  const int width = count[last];
  double* q = scratch.q.data();
  for (;;) {
    const double base = partial[last];
    for (int c = 0; c < width; ++c) q[c] += base + u_last[c];
    q += width;
    int i = last - 1;
    while (i >= 0 && ++digit[i] == count[i]) digit[i--] = 0;
    if (i < 0) break;
    for (int l = i; l < last; ++l) partial[l + 1] = partial[l] + u[l][digit[l]];
  }
}

// The codes of the successors of the kernel's bound state (SuccessorCodes).
void SuccessorSlotsOf(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                      const TransitionKernel& kernel, std::vector<int>& codes) {
  codes.resize(kernel.num_successors());
  SuccessorCodes(game, analysis, kernel, codes);
}

// sum_k next_k V_k over the transient successors of slot j (the policy
// pushed forward in scratch.next): P_pi V of the slot. Four interleaved
// lanes, as in SoftmaxClasses.
double ExpectedValue(std::span<const int> slots, std::span<const double> value,
                     const SlotScratch& scratch) {
  double expected[4] = {0.0, 0.0, 0.0, 0.0};
  const double* next = scratch.next.data();
  for (size_t k = 0; k < slots.size(); ++k) {
    if (slots[k] >= 0) expected[k & 3] += next[k] * value[slots[k]];
  }
  return (expected[0] + expected[1]) + (expected[2] + expected[3]);
}

// What the CCP keeps of slot j's policy (in scratch.q, pushed forward in
// scratch.next, kernel bound to s_j): its summary (SummaryEntry).
void Summarize(const StreamedGame& streamed, long long j, double entropy, SlotScratch& scratch,
               double* summary) {
  const TransitionKernel& kernel = scratch.kernel;
  const int agents = streamed.game.num_agents();
  const std::span<const int> slots = streamed.pattern->SuccessorSlots(j);
  const std::span<const int> locals = streamed.pattern->Locals(j);
  double* marginal[16];
  double* end[16];
  int count[16];
  int width[16];
  double* cursor = summary + kAgentEntries;
  for (int i = 0; i < agents; ++i) {
    count[i] = kernel.local_actions(i);
    marginal[i] = cursor;
    cursor += count[i];
  }
  for (int i = 0; i < agents; ++i) {
    width[i] = static_cast<int>(streamed.game.agent(i).Neighbours(locals[i]).size());
    end[i] = cursor;
    cursor += width[i];
  }
  std::fill(summary, cursor, 0.0);
  summary[kEntropy] = entropy;
  AddMarginals(scratch.q.data(), agents, count, marginal, scratch.reduced);
  // The terminal mass: absorbed, into T unless by a swap, and by each
  // agent's next local state (the marginals of the terminal part of the
  // pushed-forward row).
  double absorbed[4] = {0.0, 0.0, 0.0, 0.0};
  double target = 0.0;
  const double* next = scratch.next.data();
  const int joint_states = streamed.game.num_joint_states();
  std::vector<double>& terminal = scratch.successor_values;
  terminal.resize(slots.size());
  for (size_t k = 0; k < slots.size(); ++k) {
    if (slots[k] >= 0) {
      terminal[k] = 0.0;
    } else {
      absorbed[k & 3] += next[k];
      terminal[k] = next[k];
      const int end_index = EndOfCode(slots[k]);
      if (end_index < joint_states && streamed.game.IsTarget(end_index)) target += next[k];
    }
  }
  summary[kAbsorbed] = (absorbed[0] + absorbed[1]) + (absorbed[2] + absorbed[3]);
  summary[kTarget] = target;
  AddMarginals(terminal.data(), agents, width, end, scratch.reduced);
}

// The one-step gain sum_c pi(c) (c(j, c) - w log pi(c)) under `reward` of the
// policy of slot j summarized in `summary`: every term of c(j, c) is linear
// in what the summary keeps (the step's end mass, u_i's agent marginals, t's
// factors by target mass and by each agent's next local state).
double SummarizedGain(const StreamedGame& streamed, const FactoredReward& reward, double step,
                      double weight, long long j, const double* summary) {
  const MarkovGame& game = streamed.game;
  const int agents = game.num_agents();
  const std::span<const int> locals = streamed.pattern->Locals(j);
  double gain = step * (1.0 + summary[kAbsorbed]) + weight * summary[kEntropy] +
                reward.target_end * summary[kTarget];
  const double* entry = summary + kAgentEntries;
  for (int i = 0; i < agents; ++i) {
    const int count = streamed.classes->Count(i, locals[i]);
    const double* u = reward.local[i].data() + streamed.classes->Offset(i, locals[i]);
    for (int c = 0; c < count; ++c) gain += entry[c] * u[c];
    entry += count;
  }
  for (int i = 0; i < agents; ++i) {
    const std::span<const int> around = game.agent(i).Neighbours(locals[i]);
    if (!reward.local_end.empty()) {
      for (size_t d = 0; d < around.size(); ++d) gain += entry[d] * reward.local_end[i][around[d]];
    }
    entry += around.size();
  }
  return gain;
}

// Binds the kernel to slot j and puts its soft policy over joint classes in
// scratch.q (ClassValues, then SoftmaxClasses); returns V(s_j) and the
// policy's mean Q in `mean_q`.
double SlotPolicy(const StreamedGame& streamed, const FactoredReward& reward, double weight,
                  double step, const SuccessorValueTable& after, long long j, SlotScratch& scratch,
                  double& mean_q) {
  scratch.kernel.BindLocal(streamed.pattern->Locals(j));
  ClassValues(streamed.game, *streamed.classes, reward, step, after, streamed.pattern->Locals(j),
              streamed.pattern->SuccessorSlots(j), scratch);
  return SoftmaxClasses(scratch.q.data(), static_cast<int>(scratch.q.size()), weight, mean_q);
}

// The residual (relative, as the solve's tolerance) below which the next
// backup is expected to end the solve, and summarizes.
constexpr double kSummarizeResidual = 1e-4;

// BiCGSTAB iterations of a Newton evaluation and of the visits (as the dense
// path gives a large chain, soft_bellman.cpp).
constexpr int kNewtonIterations = 500;
// BiCGSTAB iterations of a Newton evaluation in a trial of a multiplier
// search: a policy of l = 20 takes about 20 on four agents on 16 cells, one
// of l = 2,000 hundreds (a third of the initial guess's time went there).
constexpr int kTrialEvaluationIterations = 100;

bool Evaluate(TransientChainSolver& chain, const Eigen::VectorXd& gain, Eigen::VectorXd& value,
              double tolerance) {
  if (chain.size() <= kDirectSolveLimit) {
    return chain.Solve(/*transpose=*/false, gain, value, tolerance);
  }
  return chain.TrySolve(/*transpose=*/false, gain, value, tolerance, kNewtonIterations);
}

// The relative residual of the evaluated warm start: a starting point, whose
// Bellman residual (about 0.5 on four_agent_4x4) is the policy's, not the
// evaluation's; at 1e-10 the evaluation cost what it saved.
constexpr double kWarmEvaluationTolerance = 1e-6;

}  // namespace

void StreamedSoftSolver::Backup(const FactoredReward& reward, double weight, double step,
                                const std::vector<double>& value, std::vector<double>& backup,
                                Eigen::VectorXd& gain, bool summarize) {
  const StreamedGame& streamed = *streamed_;
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  summary_.resize(streamed.summary_start.back());
  ++rows_stamp_;  // new rows
  SuccessorValueTable after;
  after.Fill(reward, step, value);
  ParallelForStates(
      n, streamed.game.num_joint_actions(), options_.threads, [&](long long begin, long long end) {
        SlotScratch scratch(streamed.game, *streamed.classes);
        for (long long j = begin; j < end; ++j) {
          double mean_q = 0.0;
          const double v = SlotPolicy(streamed, reward, weight, step, after, j, scratch, mean_q);
          chain_.SetRow(j, scratch.kernel, scratch.q, scratch.next);
          const double expected =
              ExpectedValue(streamed.pattern->SuccessorSlots(j), value, scratch);
          if (summarize) {
            Summarize(streamed, j, (v - mean_q) / weight, scratch,
                      summary_.data() + streamed.summary_start[j]);
          }
          backup[j] = v;
          // sum_c pi (c - w log pi) = V - sum_c pi E_c (w log pi = Q - V).
          gain[j] = v - expected;
        }
      });
}

void StreamedSoftSolver::SummarizeOnly(const FactoredReward& reward, double weight, double step,
                                       const std::vector<double>& value) {
  const StreamedGame& streamed = *streamed_;
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  summary_.resize(streamed.summary_start.back());
  SuccessorValueTable after;
  after.Fill(reward, step, value);
  ParallelForStates(
      n, streamed.game.num_joint_actions(), options_.threads, [&](long long begin, long long end) {
        SlotScratch scratch(streamed.game, *streamed.classes);
        for (long long j = begin; j < end; ++j) {
          double mean_q = 0.0;
          const double v = SlotPolicy(streamed, reward, weight, step, after, j, scratch, mean_q);
          scratch.next.resize(scratch.kernel.num_successors());
          scratch.kernel.PushForward(scratch.q, scratch.next);
          Summarize(streamed, j, (v - mean_q) / weight, scratch,
                    summary_.data() + streamed.summary_start[j]);
        }
      });
}

bool StreamedSoftSolver::UniformValue(const FactoredReward& reward, double weight, double step,
                                      Eigen::VectorXd& value) {
  const StreamedGame& streamed = *streamed_;
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  Eigen::VectorXd gain(n);
  SuccessorValueTable after;
  after.Fill(reward, step, std::vector<double>(n, 0.0));
  ++rows_stamp_;  // new rows
  ParallelForStates(
      n, streamed.game.num_joint_actions(), options_.threads, [&](long long begin, long long end) {
        SlotScratch scratch(streamed.game, *streamed.classes);
        for (long long j = begin; j < end; ++j) {
          // c(j, c): Q with no value after the step.
          scratch.kernel.BindLocal(streamed.pattern->Locals(j));
          ClassValues(streamed.game, *streamed.classes, reward, step, after,
                      streamed.pattern->Locals(j), streamed.pattern->SuccessorSlots(j), scratch);
          const int count = static_cast<int>(scratch.q.size());
          double sum = 0.0;
          for (double c : scratch.q) sum += c;
          gain[j] = sum / count + weight * std::log(static_cast<double>(count));
          std::fill(scratch.q.begin(), scratch.q.end(), 1.0 / count);
          chain_.SetRow(j, scratch.kernel, scratch.q, scratch.next);
        }
      });
  value = Eigen::VectorXd::Zero(n);
  const bool solved = chain_.size() <= kDirectSolveLimit
                          ? chain_.Solve(/*transpose=*/false, gain, value)
                          : chain_.TrySolve(/*transpose=*/false, gain, value, 1e-14, 5000);
  if (!solved) return false;
  return value.allFinite() && value.maxCoeff() <= options_.divergence_value &&
         value.minCoeff() >= -options_.divergence_value;
}

std::vector<double> SummarizedGains(const StreamedGame& streamed, const StreamedSolution& solution,
                                    const FactoredReward& reward, double step, double weight,
                                    int threads) {
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  std::vector<double> gains(n);
  ParallelForStates(
      n, streamed.game.num_joint_actions(), threads, [&](long long begin, long long end) {
        for (long long j = begin; j < end; ++j) {
          gains[j] = SummarizedGain(streamed, reward, step, weight, j,
                                    solution.summary.data() + streamed.summary_start[j]);
        }
      });
  return gains;
}

bool StreamedSoftSolver::EvaluateWarm(const FactoredReward& reward, double weight, double step,
                                      const StreamedSolution& warm, int budget,
                                      std::vector<double>& value) {
  const StreamedGame& streamed = *streamed_;
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  if (warm.chain_stamp == 0 || warm.chain_stamp != rows_stamp_ ||
      static_cast<long long>(warm.value.size()) != n ||
      static_cast<long long>(warm.summary.size()) != streamed.summary_start.back()) {
    return false;
  }
  const std::vector<double> gains =
      SummarizedGains(streamed, warm, reward, step, weight, options_.threads);
  const Eigen::VectorXd gain = Eigen::Map<const Eigen::VectorXd>(gains.data(), n);
  Eigen::VectorXd evaluated = Eigen::Map<const Eigen::VectorXd>(warm.value.data(), n);
  const bool solved = budget > 0 ? chain_.TrySolve(/*transpose=*/false, gain, evaluated,
                                                   kWarmEvaluationTolerance, budget)
                                 : Evaluate(chain_, gain, evaluated, kWarmEvaluationTolerance);
  if (!solved || !evaluated.allFinite() ||
      evaluated.cwiseAbs().maxCoeff() > options_.divergence_value) {
    return false;
  }
  for (long long j = 0; j < n; ++j) value[j] = evaluated[j];
  return true;
}

StreamedSolution StreamedSoftSolver::Solve(std::shared_ptr<const FactoredReward> reward,
                                           double weight, double shift,
                                           const StreamedSolution* warm, int max_newton_steps,
                                           int evaluation_budget) {
  const StreamedGame& streamed = *streamed_;
  const auto started = std::chrono::steady_clock::now();
  StreamedSolution solution;
  solution.weight = weight;
  solution.shift = shift;
  const long long n = static_cast<long long>(streamed.analysis.transient.size());
  if (n == 0 || weight <= 0.0) {
    solution.status = n == 0 ? SolveStatus::kConverged : SolveStatus::kSolverFailure;
    solution.message = n == 0 ? "no transient states" : "entropy weight must be positive";
    solution.reward = std::move(reward);
    return solution;
  }
  const double step = reward->step - shift;
  const int start_slot = streamed.analysis.transient_slot[streamed.game.initial_state()];
  std::vector<double> value = warm != nullptr && static_cast<long long>(warm->value.size()) == n
                                  ? warm->value
                                  : std::vector<double>(n, 0.0);
  if (warm != nullptr) EvaluateWarm(*reward, weight, step, *warm, evaluation_budget, value);
  std::vector<double> backup(n);
  Eigen::VectorXd evaluated(n);
  Eigen::VectorXd gain(n);
  bool restarted = false;
  // Only the last backup's summaries are kept: a backup summarizes when the
  // Newton step before it started from a residual small enough for it to
  // converge (Newton squares the residual, times about 0.02 on the shipped
  // worlds); a last backup that did not is summarized after the loop.
  double previous_residual = std::numeric_limits<double>::infinity();
  bool summarized = false;
  for (int newton = 0;; ++newton) {
    const double scale = std::max(1.0, std::abs(value[start_slot]));
    summarized = previous_residual <= kSummarizeResidual * scale;
    Backup(*reward, weight, step, value, backup, gain, summarized);
    double residual = 0.0;
    bool finite = true;
    for (long long j = 0; j < n; ++j) {
      residual = std::max(residual, std::abs(backup[j] - value[j]));
      finite = finite && std::isfinite(backup[j]);
    }
    solution.iterations = newton;
    if (!finite || std::abs(backup[start_slot]) > options_.divergence_value) {
      solution.status = SolveStatus::kDiverged;
      solution.message = "soft values grow without bound";
      break;
    }
    // `backup` keeps the values this backup read: its policy's.
    value.swap(backup);
    previous_residual = residual;
    if (residual <= options_.residual_tolerance * std::max(1.0, std::abs(value[start_slot]))) {
      solution.status = SolveStatus::kConverged;
      break;
    }
    if (newton >= (max_newton_steps >= 0 ? max_newton_steps : options_.max_newton_steps)) {
      solution.status = SolveStatus::kIterationLimit;
      solution.message = "Bellman residual " + std::to_string(residual);
      break;
    }
    // Newton step: (I - P_pi) V = sum_c pi (c - w log pi), inexact (1e-7 of
    // the residual); a (nearly) singular evaluation restarts once from the
    // value of the uniform policy, as the dense path does.
    for (long long j = 0; j < n; ++j) evaluated[j] = value[j];
    const bool solved = evaluation_budget > 0
                            ? chain_.TrySolve(/*transpose=*/false, gain, evaluated, 1e-7 * residual,
                                              evaluation_budget)
                            : Evaluate(chain_, gain, evaluated, 1e-7 * residual);
    if (!solved && evaluation_budget > 0) {
      solution.status = SolveStatus::kDiverged;
      solution.message = "the policy is too long to evaluate in a trial";
      break;
    }
    const bool bounded = solved && evaluated.allFinite() &&
                         evaluated.minCoeff() >= -options_.divergence_value &&
                         evaluated.maxCoeff() <= options_.divergence_value;
    if (!bounded && !restarted) {
      restarted = true;
      if (UniformValue(*reward, weight, step, evaluated)) {
        for (long long j = 0; j < n; ++j) value[j] = evaluated[j];
        continue;
      }
    }
    if (!bounded) {
      solution.status = SolveStatus::kDiverged;
      solution.message =
          solved && evaluated.allFinite() && evaluated.minCoeff() >= -options_.divergence_value
              ? "policy evaluation unbounded"
              : "the softmax policy never ends";
      break;
    }
    for (long long j = 0; j < n; ++j) value[j] = evaluated[j];
  }
  // A policy that never ends from a slot it reaches (probabilities below the
  // double range) has no finite visits: a large chain's BiCGSTAB then fails
  // (TryVisits below), a small one's LU needs the exact graph search.
  const bool large = chain_.size() > kDirectSolveLimit;
  if (solution.status != SolveStatus::kDiverged && !large && chain_.NeverEndingSlot() >= 0) {
    solution.status = SolveStatus::kDiverged;
    solution.message = "the softmax policy never ends";
  }
  if (solution.status == SolveStatus::kConverged ||
      (solution.status == SolveStatus::kIterationLimit && !large)) {
    solution.visits = large ? chain_.TryVisits(kNewtonIterations) : chain_.Visits();
    if (solution.visits.empty()) {
      solution.status = SolveStatus::kDiverged;
      solution.message = "the softmax policy nearly never ends";
    } else {
      if (!summarized) SummarizeOnly(*reward, weight, step, backup);
      solution.summary = summary_;
      solution.policy_value = backup;
      double objective = 0.0;
      for (long long j = 0; j < n; ++j) objective += solution.visits[j] * gain[j];
      solution.objective = objective;
    }
  }
  solution.value = std::move(value);
  solution.reward = std::move(reward);
  if (!solution.summary.empty()) solution.chain_stamp = rows_stamp_;
  solution.seconds = Seconds(started);
  return solution;
}

namespace {

// Visits times (1 + absorption): l_full.
double StreamedLength(const StreamedGame& streamed, const StreamedSolution& s) {
  double length = 0.0;
  for (size_t j = 0; j < s.visits.size(); ++j) {
    length += s.visits[j] * (1.0 + s.summary[streamed.summary_start[j] + kAbsorbed]);
  }
  return length;
}

// Solves the program (with its cap, if any) from `warm`; *lambda gets the
// multiplier. `trial` (may be empty) is called after each solve of the
// multiplier search.
StreamedSolution SolveStreamedProgram(StreamedSoftSolver& solver, const StreamedGame& streamed,
                                      std::shared_ptr<const FactoredReward> reward, double weight,
                                      std::optional<double> max_length,
                                      const StreamedSolution* warm, double* lambda,
                                      const CappedSearchOptions& search,
                                      const std::function<void()>& trial = nullptr) {
  const auto started = std::chrono::steady_clock::now();
  int solves = 1;
  StreamedSolution solution = CappedSearch<StreamedSolution>(
      [&](double shift, const StreamedSolution* from, int max_steps) {
        StreamedSolution s = solver.Solve(reward, weight, shift, from, max_steps,
                                          max_steps >= 0 ? kTrialEvaluationIterations : 0);
        // Report the objective of the unshifted program: add back lambda * l.
        if (shift != 0.0 && Usable(s)) s.objective += shift * StreamedLength(streamed, s);
        if (trial) trial();
        return s;
      },
      [&](const StreamedSolution& s) { return StreamedLength(streamed, s); },
      [&] {
        // c <= step + max(0, max t + step) + sum_i max u_i.
        double top = reward->step;
        const double ends = *std::max_element(reward->end.begin(), reward->end.end());
        top += std::max(0.0, ends + reward->step);
        for (const std::vector<double>& u : reward->local) {
          top += u.empty() ? 0.0 : *std::max_element(u.begin(), u.end());
        }
        return std::max(0.0, top);
      },
      weight, streamed.game.num_joint_actions(), max_length, warm, lambda, &solves, search);
  solution.seconds = Seconds(started);
  solution.iterations = std::max(solution.iterations, solves);
  return solution;
}

// The multiplier searches: the initial guess's cap binds by design (its
// program is unbounded without it wherever the entropy a step can earn
// exceeds its cost), so its free solve gets 3 Newton steps instead of 12: on
// four agents on 16 cells it converged in 11, at l = 6,756.
constexpr CappedSearchOptions kInitialGuessSearch{.free_steps = 3, .log_secant = true};
constexpr CappedSearchOptions kSubproblemSearch{.log_secant = true};

// The floor of the linearization's logarithms, as the dense path's.
constexpr double kFloor = 1e-300;

// log pi_i(c | s^i) of class-level local occupancies (the end action last),
// floored.
std::vector<std::vector<double>> LogLocalPolicies(const StreamedGame& streamed,
                                                  const std::vector<std::vector<double>>& local) {
  std::vector<std::vector<double>> log_local(local.size());
  for (size_t i = 0; i < local.size(); ++i) {
    const std::vector<int>& start = streamed.local_start[i];
    log_local[i].assign(local[i].size(), std::log(kFloor));
    for (size_t s = 0; s + 1 < start.size(); ++s) {
      double y = 0.0;
      for (int e = start[s]; e < start[s + 1]; ++e) y += local[i][e];
      if (y <= 0.0) continue;
      for (int e = start[s]; e < start[s + 1]; ++e) {
        log_local[i][e] = std::log(std::max(kFloor, local[i][e] / y));
      }
    }
  }
  return log_local;
}

// t per end from its factors (FactoredReward).
void FillEnds(const StreamedGame& streamed, FactoredReward& reward) {
  const MarkovGame& game = streamed.game;
  const int agents = game.num_agents();
  std::vector<int> locals(agents);
  auto local_ends = [&](int s) {
    if (reward.local_end.empty()) return 0.0;
    game.DecodeState(s, locals);
    double sum = 0.0;
    for (int i = 0; i < agents; ++i) sum += reward.local_end[i][locals[i]];
    return sum;
  };
  const int joint_states = game.num_joint_states();
  reward.end.assign(static_cast<size_t>(joint_states) * (game.swaps_collide() ? 2 : 1), 0.0);
  for (int s : streamed.analysis.absorbing) {
    reward.end[s] = local_ends(s) + (game.IsTarget(s) ? reward.target_end : 0.0);
  }
  if (game.swaps_collide()) {
    for (int s = 0; s < joint_states; ++s) reward.end[joint_states + s] = local_ends(s);
  }
}

}  // namespace

// The CCP subproblem's reward linearized at `local` (class level):
// t(s') = reach [s' in T] + beta sum_i log pi_i(eps | s'^i), u_i = beta log pi_i.
std::shared_ptr<const FactoredReward> LinearizedStreamedReward(
    const StreamedGame& streamed, const std::vector<std::vector<double>>& local,
    const CcpOptions& options) {
  const MarkovGame& game = streamed.game;
  const int agents = game.num_agents();
  const double beta = options.correlation_weight;
  const std::vector<std::vector<double>> log_local = LogLocalPolicies(streamed, local);
  auto reward = std::make_shared<FactoredReward>();
  reward->step = -options.length_weight;
  reward->target_end = options.reach_weight;
  reward->local.resize(agents);
  reward->local_end.resize(agents);
  for (int i = 0; i < agents; ++i) {
    const std::vector<int>& start = streamed.local_start[i];
    reward->local[i].resize(streamed.classes->Total(i));
    reward->local_end[i].resize(game.agent(i).num_states());
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      for (int c = 0; c < streamed.classes->Count(i, s); ++c) {
        reward->local[i][streamed.classes->Offset(i, s) + c] = beta * log_local[i][start[s] + c];
      }
      reward->local_end[i][s] = beta * log_local[i][start[s + 1] - 1];
    }
  }
  FillEnds(streamed, *reward);
  return reward;
}

namespace {

// The reward of an entropy-regularized start: reach [s' in T] at the end,
// step `step`, and u_i = transition_entropy_weight H(T^i(s^i, c)) + weight
// log m(c), the entropy of a class's uniform split.
std::shared_ptr<const FactoredReward> StartReward(const StreamedGame& streamed, double reach,
                                                  double step, double transition_entropy_weight,
                                                  double weight) {
  const MarkovGame& game = streamed.game;
  const ActionClasses& classes = *streamed.classes;
  auto reward = std::make_shared<FactoredReward>();
  reward->step = step;
  reward->local.resize(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    reward->local[i].resize(classes.Total(i));
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      for (int c = 0; c < classes.Count(i, s); ++c) {
        const double h = game.agent(i).TransitionEntropy(s, classes.Members(i, s, c)[0]);
        reward->local[i][classes.Offset(i, s) + c] =
            transition_entropy_weight * h + weight * std::log(classes.Multiplicity(i, s, c));
      }
    }
  }
  reward->target_end = reach;
  FillEnds(streamed, *reward);
  return reward;
}

// A full-action start (baseline, random): its metrics, and its local
// occupancies over classes with each agent's split within the classes.
struct FullStart {
  bool ok = false;
  std::string failure;
  PolicyMetrics metrics;
  std::vector<std::vector<double>> local;  // class level
  std::vector<std::vector<double>> split;  // per agent: s * |A_i| + a
};

FullStart EvaluateFullStart(const StreamedGame& streamed, const PolicyRowFn& rows, int threads) {
  const MarkovGame& game = streamed.game;
  const ReachAvoidAnalysis& analysis = streamed.analysis;
  const ActionClasses& classes = *streamed.classes;
  FullStart start;
  TransientChainSolver chain(game, analysis, streamed.pattern);
  chain.SetPolicy(rows, threads);
  const long long never = chain.NeverEndingSlot();
  if (never >= 0) {
    start.failure = ImproperPolicyError(game, analysis.transient[never]).what();
    return start;
  }
  const std::vector<double> visits = chain.Visits();
  const OccupancyMeasure occupancy = OccupancyFromVisits(game, analysis, rows, visits);
  const std::vector<std::vector<double>> full = LocalOccupancies(game, analysis, rows, occupancy);
  start.metrics = EvaluatePolicy(game, analysis, rows, occupancy, full);
  start.local.resize(game.num_agents());
  start.split.resize(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    const int actions = game.agent(i).num_actions();
    const std::vector<int>& at = streamed.local_start[i];
    start.local[i].assign(at.back(), 0.0);
    start.split[i].assign(static_cast<size_t>(game.agent(i).num_states()) * actions, 0.0);
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      const double* x = full[i].data() + static_cast<size_t>(s) * (actions + 1);
      for (int c = 0; c < classes.Count(i, s); ++c) {
        double mass = 0.0;
        for (int a : classes.Members(i, s, c)) mass += x[a];
        start.local[i][at[s] + c] = mass;
        const int m = classes.Multiplicity(i, s, c);
        for (int a : classes.Members(i, s, c)) {
          start.split[i][static_cast<size_t>(s) * actions + a] = mass > 0.0 ? x[a] / mass : 1.0 / m;
        }
      }
      start.local[i][at[s + 1] - 1] = x[actions];
    }
  }
  start.ok = true;
  return start;
}

// Uniform splits: what the entropy-regularized starts' policies have.
std::vector<std::vector<double>> UniformSplits(const StreamedGame& streamed) {
  const MarkovGame& game = streamed.game;
  std::vector<std::vector<double>> split(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    const int actions = game.agent(i).num_actions();
    split[i].resize(static_cast<size_t>(game.agent(i).num_states()) * actions);
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      for (int a = 0; a < actions; ++a) {
        const int c = streamed.classes->ClassOf(i, s, a);
        split[i][static_cast<size_t>(s) * actions + a] =
            1.0 / streamed.classes->Multiplicity(i, s, c);
      }
    }
  }
  return split;
}

// The rows of the random start `seed`: the dense path's RandomPolicy, row
// by row (SplitMix64 jumps to a row's first draw).
PolicyRowFn RandomRows(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       std::uint64_t seed) {
  const int actions = game.num_joint_actions();
  return [&analysis, actions, seed](int s, std::span<double> row) {
    const std::uint64_t draws = 4ULL * static_cast<std::uint64_t>(actions) *
                                static_cast<std::uint64_t>(analysis.transient_slot[s]);
    RandomStream random(seed + draws * 0x9e3779b97f4a7c15ULL);
    double sum = 0.0;
    for (int a = 0; a < actions; ++a) {
      double noise = 0.0;
      for (int k = 0; k < 4; ++k) noise += random.Uniform();
      const double p = std::exp(2.0 * std::sqrt(3.0) * (noise - 2.0));
      row[a] = p;
      sum += p;
    }
    for (int a = 0; a < actions; ++a) row[a] /= sum;
  };
}

}  // namespace

StreamedGame::StreamedGame(const MarkovGame& game_in, const ReachAvoidAnalysis& analysis_in)
    : game(game_in),
      analysis(analysis_in),
      classes(std::make_shared<const ActionClasses>(game_in, /*merge=*/true)),
      pattern(std::make_shared<const ChainPattern>(game_in, analysis_in)) {
  const long long n = static_cast<long long>(analysis.transient.size());
  summary_start.assign(1, 0);
  for (long long j = 0; j < n; ++j) {
    const std::span<const int> locals = pattern->Locals(j);
    long long entries = kAgentEntries;
    for (int i = 0; i < game.num_agents(); ++i) {
      entries += classes->Count(i, locals[i]) +
                 static_cast<long long>(game.agent(i).Neighbours(locals[i]).size());
    }
    summary_start.push_back(summary_start.back() + entries);
  }
  local_start.resize(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    local_start[i].push_back(0);
    for (int s = 0; s < game.agent(i).num_states(); ++s) {
      local_start[i].push_back(local_start[i].back() + classes->Count(i, s) + 1);
    }
  }
}

std::vector<std::vector<double>> LocalClassOccupancies(const StreamedGame& streamed,
                                                       const StreamedSolution& solution) {
  const MarkovGame& game = streamed.game;
  const int agents = game.num_agents();
  std::vector<std::vector<double>> local(agents);
  for (int i = 0; i < agents; ++i) local[i].assign(streamed.local_start[i].back(), 0.0);
  for (size_t j = 0; j < solution.visits.size(); ++j) {
    const double y = solution.visits[j];
    if (y == 0.0) continue;
    const std::span<const int> locals = streamed.pattern->Locals(static_cast<long long>(j));
    const double* entry = solution.summary.data() + streamed.summary_start[j] + kAgentEntries;
    for (int i = 0; i < agents; ++i) {
      const int count = streamed.classes->Count(i, locals[i]);
      double* x = local[i].data() + streamed.local_start[i][locals[i]];
      for (int c = 0; c < count; ++c) x[c] += y * entry[c];
      entry += count;
    }
    for (int i = 0; i < agents; ++i) {
      const std::span<const int> around = game.agent(i).Neighbours(locals[i]);
      for (size_t d = 0; d < around.size(); ++d) {
        if (entry[d] != 0.0) local[i][streamed.local_start[i][around[d] + 1] - 1] += y * entry[d];
      }
      entry += around.size();
    }
  }
  return local;
}

PolicyMetrics StreamedMetrics(const StreamedGame& streamed, const StreamedSolution& solution,
                              const std::vector<std::vector<double>>& local) {
  PolicyMetrics metrics;
  double joint_entropy = 0.0;
  for (size_t j = 0; j < solution.visits.size(); ++j) {
    const double y = solution.visits[j];
    const double* summary = solution.summary.data() + streamed.summary_start[j];
    metrics.expected_length += y * (1.0 + summary[kAbsorbed]);
    metrics.reach_avoid += y * summary[kTarget];
    joint_entropy += y * summary[kEntropy];
  }
  double local_entropy = 0.0;
  for (size_t i = 0; i < local.size(); ++i) {
    const std::vector<int>& start = streamed.local_start[i];
    for (size_t s = 0; s + 1 < start.size(); ++s) {
      double y = 0.0;
      for (int e = start[s]; e < start[s + 1]; ++e) y += local[i][e];
      if (y <= 0.0) continue;
      for (int e = start[s]; e < start[s + 1]; ++e) {
        const double v = local[i][e];
        if (v > 0.0) local_entropy += v * (std::log(y) - std::log(v));
      }
    }
  }
  metrics.total_correlation_bound = local_entropy - joint_entropy;
  return metrics;
}

Policy ExpandStreamedPolicy(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                            const StreamedPolicy& policy, int threads) {
  const int actions = game.num_joint_actions();
  const long long n = static_cast<long long>(analysis.transient.size());
  // Rows straight into the policy's storage (Policy::FromDense).
  std::vector<double> dense(static_cast<size_t>(n) * actions);
  if (policy.start_rows) {
    ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
      for (long long j = begin; j < end; ++j) {
        policy.start_rows(analysis.transient[j],
                          std::span<double>(dense.data() + j * actions, actions));
      }
    });
    return Policy::FromDense(game.num_joint_states(), actions, analysis.transient,
                             std::move(dense));
  }
  const StreamedSolution& solution = policy.solution;
  const ActionClasses& classes = *policy.classes;
  const double step = solution.reward->step - solution.shift;
  SuccessorValueTable after;
  after.Fill(*solution.reward, step, solution.policy_value);
  ParallelForStates(n, actions, threads, [&](long long begin, long long end) {
    SlotScratch scratch(game, classes);
    std::vector<int> locals(game.num_agents());
    std::vector<int> slots;
    for (long long j = begin; j < end; ++j) {
      game.DecodeState(analysis.transient[j], locals);
      scratch.kernel.Bind(analysis.transient[j]);
      SuccessorSlotsOf(game, analysis, scratch.kernel, slots);
      ClassValues(game, classes, *solution.reward, step, after, locals, slots, scratch);
      double mean_q = 0.0;
      SoftmaxClasses(scratch.q.data(), static_cast<int>(scratch.q.size()), solution.weight, mean_q);
      // pi(a) = pi(class of a) prod_i q_i(a^i | s^i, c^i), over joint actions.
      double* row = dense.data() + j * actions;
      for (int a = 0; a < actions; ++a) {
        int c = 0;
        double p = 1.0;
        for (int i = 0; i < game.num_agents(); ++i) {
          const int local = game.LocalAction(a, i);
          c = c * scratch.kernel.local_actions(i) + classes.ClassOf(i, locals[i], local);
          p *=
              policy.split[i][static_cast<size_t>(locals[i]) * game.agent(i).num_actions() + local];
        }
        row[a] = p * scratch.q[c];
      }
    }
  });
  return Policy::FromDense(game.num_joint_states(), actions, analysis.transient, std::move(dense));
}

MinDependencyResult SynthesizeStreamed(const std::shared_ptr<const StreamedGame>& streamed_game,
                                       const CcpOptions& options, const std::string& name,
                                       const PolicyRowFn& baseline_rows, std::uint64_t seed,
                                       double reach_entropy_weight,
                                       const std::function<void(const CcpIterate&)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  const StreamedGame& streamed = *streamed_game;
  const MarkovGame& game = streamed.game;
  MinDependencyResult result;
  StreamedSoftSolver solver(streamed_game, options.soft);
  auto policy = std::make_shared<StreamedPolicy>();
  policy->classes = streamed.classes;

  // Trace rows: row 0 is the start, then one per CCP iteration.
  std::vector<std::vector<double>> local;
  auto record = [&](int iteration, const StreamedSolution* solution, double lambda,
                    const FullStart* full) {
    CcpIterate row;
    row.iteration = iteration;
    row.length_multiplier = lambda;
    PolicyMetrics m;
    bool usable = true;
    if (full != nullptr) {
      usable = full->ok;
      row.status = full->ok ? SolveStatus::kConverged : SolveStatus::kSolverFailure;
      row.message = full->failure;
      m = full->metrics;
      local = full->local;
    } else {
      row.status = solution->status;
      row.message = solution->message;
      row.solver_iterations = solution->iterations;
      row.seconds = solution->seconds;
      row.subproblem_objective = solution->objective;
      usable = Usable(*solution);
      if (usable) {
        local = LocalClassOccupancies(streamed, *solution);
        m = StreamedMetrics(streamed, *solution, local);
      }
    }
    if (usable) {
      row.total_correlation_bound = m.total_correlation_bound;
      row.reach_avoid = m.reach_avoid;
      row.expected_length = m.expected_length;
      row.objective = options.reach_weight * m.reach_avoid -
                      options.length_weight * m.expected_length -
                      options.correlation_weight * m.total_correlation_bound;
      result.metrics = m;
    }
    result.trace.push_back(row);
    if (progress) progress(row);
    return usable;
  };

  // The start.
  StreamedSolution current;
  bool started_ok = false;
  std::string start_name = name == "entropy" ? "initial guess" : "start";
  if (name == "entropy" || name == "reach") {
    double lambda = 0.0;
    if (name == "entropy") {
      const InitialGuessOptions& guess = options.initial_guess;
      // Its dozen solves take the time of 10 to 60 CCP iterations on four
      // robots: each one is a progress row of its own (CcpIterate::trial).
      std::function<void()> trial;
      if (progress) {
        trial = [&progress] {
          CcpIterate row;
          row.trial = true;
          progress(row);
        };
      }
      current = SolveStreamedProgram(solver, streamed,
                                     StartReward(streamed, guess.reach_weight, -guess.length_weight,
                                                 guess.entropy_weight, guess.entropy_weight),
                                     guess.entropy_weight, guess.max_length, nullptr, &lambda,
                                     kInitialGuessSearch, trial);
    } else {
      // max v - delta_r l + w H with delta_r = 1.25 w log|A| (bounded).
      const double w = reach_entropy_weight;
      const double delta = 1.25 * w * std::log(static_cast<double>(game.num_joint_actions()));
      current = solver.Solve(StartReward(streamed, options.reach_weight, -delta, 0.0, w), w, 0.0,
                             nullptr);
    }
    policy->split = UniformSplits(streamed);
    started_ok = record(0, &current, lambda, nullptr);
    if (!started_ok) {
      result.failure = start_name + ": " + ToString(current.status) + " " + current.message;
    }
  } else {
    const PolicyRowFn rows =
        name == "baseline" ? baseline_rows : RandomRows(game, streamed.analysis, seed);
    const FullStart full = EvaluateFullStart(streamed, rows, options.soft.threads);
    policy->split = full.split;
    policy->start_rows = rows;
    started_ok = record(0, nullptr, 0.0, &full);
    if (!started_ok) result.failure = start_name + ": " + full.failure;
  }

  // The iterations.
  double multiplier = 0.0;
  for (int k = 1; started_ok && k <= options.iterations; ++k) {
    const std::shared_ptr<const FactoredReward> reward =
        LinearizedStreamedReward(streamed, local, options);
    StreamedSolution next = SolveStreamedProgram(
        solver, streamed, reward, options.correlation_weight, options.max_length,
        current.value.empty() ? nullptr : &current, &multiplier, kSubproblemSearch);
    if (!record(k, &next, multiplier, nullptr)) {
      result.failure =
          "CCP iteration " + std::to_string(k) + ": " + ToString(next.status) + " " + next.message;
      break;
    }
    current = std::move(next);
    policy->start_rows = nullptr;
  }
  result.ok = result.failure.empty();
  if (!policy->start_rows) {
    result.visits = current.visits;
    current.summary.clear();
    current.visits.clear();
    policy->solution = std::move(current);
  }
  if (result.ok) result.streamed = std::move(policy);
  result.seconds = Seconds(started);
  return result;
}

}  // namespace hush::internal
