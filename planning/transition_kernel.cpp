#include "planning/transition_kernel.h"

#include <algorithm>
#include <cstring>

#include "planning/action_classes.h"
#include "planning/internal/fast_math.h"

namespace hush {
namespace {

// One axis of a contraction: out[o][j][i] = sum_l w(j, l) * in[o][l][i] for
// o < outer, j < to, i < inner, l < from, where w(j, l) is m[j * cols + l] or,
// transposed, m[l * cols + j]. Every output is summed from 0.0 over l in
// ascending order, whatever the blocking below, so the values do not depend
// on how the loops are vectorized. The sizes are small (a grid agent has 5
// actions and at most 5 neighbours, kMaxBlock here): the weights of an output
// row are loaded once, the row is accumulated four lanes at a time in
// registers, and the short lengths are compile-time constants (kFrom, kTo > 0)
// where they are common.
constexpr int kMaxBlock = 8;
using internal::Double4;

template <bool kTransposed, int kFrom>
[[gnu::always_inline]] inline void ContractRows(const double* __restrict__ in,
                                                double* __restrict__ out, int outer,
                                                int from_length, int inner, int to,
                                                const double* __restrict__ m, int cols) {
  const int from = kFrom > 0 ? kFrom : from_length;
  double w[kMaxBlock];
  for (int o = 0; o < outer; ++o) {
    const double* src = in + static_cast<size_t>(o) * from * inner;
    double* dst = out + static_cast<size_t>(o) * to * inner;
    for (int j = 0; j < to; ++j) {
      for (int l = 0; l < from; ++l) w[l] = kTransposed ? m[l * cols + j] : m[j * cols + l];
      double* row = dst + static_cast<size_t>(j) * inner;
      int i = 0;
      for (; i + 8 <= inner; i += 8) {
        Double4 low{}, high{};
        for (int l = 0; l < from; ++l) {
          const double* x = src + static_cast<size_t>(l) * inner + i;
          Double4 a, b;
          std::memcpy(&a, x, sizeof a);
          std::memcpy(&b, x + 4, sizeof b);
          low += w[l] * a;
          high += w[l] * b;
        }
        std::memcpy(row + i, &low, sizeof low);
        std::memcpy(row + i + 4, &high, sizeof high);
      }
      for (; i + 4 <= inner; i += 4) {
        Double4 sum{};
        for (int l = 0; l < from; ++l) {
          Double4 a;
          std::memcpy(&a, src + static_cast<size_t>(l) * inner + i, sizeof a);
          sum += w[l] * a;
        }
        std::memcpy(row + i, &sum, sizeof sum);
      }
      for (; i < inner; ++i) {
        double sum = 0.0;
        for (int l = 0; l < from; ++l) sum += w[l] * src[static_cast<size_t>(l) * inner + i];
        row[i] = sum;
      }
    }
  }
}

// The last axis (inner = 1): out[o][j] = sum_l w(j, l) * in[o][l], as an
// update of the whole output row per input, four outputs a lane (the weights
// transposed once, the lanes past `to` zero and not stored).
template <bool kTransposed, int kTo>
[[gnu::always_inline]] inline void ContractLast(const double* __restrict__ in,
                                                double* __restrict__ out, int outer, int from,
                                                int to_length, const double* __restrict__ m,
                                                int cols) {
  const int to = kTo > 0 ? kTo : to_length;
  Double4 low[kMaxBlock], high[kMaxBlock];
  for (int l = 0; l < from; ++l) {
    low[l] = Double4{};
    high[l] = Double4{};
    for (int j = 0; j < to; ++j) {
      const double w = kTransposed ? m[l * cols + j] : m[j * cols + l];
      if (j < 4) {
        low[l][j] = w;
      } else {
        high[l][j - 4] = w;
      }
    }
  }
  for (int o = 0; o < outer; ++o) {
    const double* src = in + static_cast<size_t>(o) * from;
    double* dst = out + static_cast<size_t>(o) * to;
    Double4 sum_low{}, sum_high{};
    for (int l = 0; l < from; ++l) {
      sum_low += low[l] * src[l];
      if (to > 4) sum_high += high[l] * src[l];
    }
    if (to == 4) {
      std::memcpy(dst, &sum_low, sizeof sum_low);
      continue;
    }
    for (int j = 0; j < std::min(to, 4); ++j) dst[j] = sum_low[j];
    for (int j = 4; j < to; ++j) dst[j] = sum_high[j - 4];
  }
}

// The general loops of an axis, for blocks larger than kMaxBlock (a
// calibrated local MDP may have more neighbours than a grid's 5).
// The general axis of ForwardAxis (inner > 1); kInner > 0 fixes its length.
template <bool kTransposed, int kInner>
[[gnu::always_inline]] inline void ForwardInner(const double* __restrict__ in,
                                                double* __restrict__ out, int outer, int from,
                                                int inner_length, int to,
                                                const double* __restrict__ m, int cols) {
  const int inner = kInner > 0 ? kInner : inner_length;
  for (int o = 0; o < outer; ++o) {
    const double* src = in + static_cast<size_t>(o) * from * inner;
    double* dst = out + static_cast<size_t>(o) * to * inner;
    for (int l = 0; l < from; ++l) {
      const double* src_row = src + static_cast<size_t>(l) * inner;
      for (int j = 0; j < to; ++j) {
        const double w = kTransposed ? m[l * cols + j] : m[j * cols + l];
        double* dst_row = dst + static_cast<size_t>(j) * inner;
        for (int i = 0; i < inner; ++i) dst_row[i] += w * src_row[i];
      }
    }
  }
}

// The last axis (inner = 1). Not transposed, matrix rows are contiguous: one
// dot product of length `from` per output. Transposed, matrix columns are:
// an axpy of length `to` per input. kLength > 0 fixes that length.
template <bool kTransposed, int kLength>
[[gnu::always_inline]] inline void ForwardLast(const double* __restrict__ in,
                                               double* __restrict__ out, int outer, int from_length,
                                               int to_length, const double* __restrict__ m,
                                               int cols) {
  const int from = !kTransposed && kLength > 0 ? kLength : from_length;
  const int to = kTransposed && kLength > 0 ? kLength : to_length;
  for (int o = 0; o < outer; ++o) {
    const double* src = in + static_cast<size_t>(o) * from;
    double* dst = out + static_cast<size_t>(o) * to;
    if constexpr (!kTransposed) {
      for (int j = 0; j < to; ++j) {
        const double* row = m + j * cols;
        double sum = 0.0;
        for (int l = 0; l < from; ++l) sum += row[l] * src[l];
        dst[j] = sum;
      }
    } else {
      for (int j = 0; j < to; ++j) dst[j] = 0.0;
      for (int l = 0; l < from; ++l) {
        const double x = src[l];
        const double* column = m + l * cols;
        for (int j = 0; j < to; ++j) dst[j] += column[j] * x;
      }
    }
  }
}

// out[o][j][i] = sum_l matrix(j, l) * in[o][l][i], where matrix(j, l) is
// m[j * cols + l] or, transposed, m[l * cols + j]. The sizes are small (a
// grid agent has 5 actions and at most 5 neighbours), so the loops are
// ordered for contiguous access, carry no zero tests, and short lengths are
// compile-time constants.
template <bool kTransposed>
[[gnu::always_inline]] inline void ForwardAxis(const double* __restrict__ in,
                                               double* __restrict__ out, int outer, int from,
                                               int inner, int to, const double* __restrict__ m,
                                               int cols) {
  if (inner == 1) {
    switch (kTransposed ? to : from) {
      case 2:
        return ForwardLast<kTransposed, 2>(in, out, outer, from, to, m, cols);
      case 3:
        return ForwardLast<kTransposed, 3>(in, out, outer, from, to, m, cols);
      case 4:
        return ForwardLast<kTransposed, 4>(in, out, outer, from, to, m, cols);
      case 5:
        return ForwardLast<kTransposed, 5>(in, out, outer, from, to, m, cols);
      default:
        return ForwardLast<kTransposed, 0>(in, out, outer, from, to, m, cols);
    }
  }
  std::fill(out, out + static_cast<size_t>(outer) * to * inner, 0.0);
  // Short inner axes get a compile-time length, so the innermost loop unrolls.
  switch (inner) {
    case 2:
      return ForwardInner<kTransposed, 2>(in, out, outer, from, inner, to, m, cols);
    case 3:
      return ForwardInner<kTransposed, 3>(in, out, outer, from, inner, to, m, cols);
    case 4:
      return ForwardInner<kTransposed, 4>(in, out, outer, from, inner, to, m, cols);
    case 5:
      return ForwardInner<kTransposed, 5>(in, out, outer, from, inner, to, m, cols);
    default:
      return ForwardInner<kTransposed, 0>(in, out, outer, from, inner, to, m, cols);
  }
}

template <bool kTransposed>
[[gnu::always_inline]] inline void ContractAxis(const double* in, double* out, int outer, int from,
                                                int inner, int to, const double* m, int cols) {
  // The blocked loops hold at most kMaxBlock weights a row (a grid agent's
  // 5 actions and neighbours); a calibrated local MDP may have more.
  if (from > kMaxBlock || to > kMaxBlock) {
    return ForwardAxis<kTransposed>(in, out, outer, from, inner, to, m, cols);
  }
  if (inner == 1) {
    switch (to) {
      case 4:
        return ContractLast<kTransposed, 4>(in, out, outer, from, to, m, cols);
      case 5:
        return ContractLast<kTransposed, 5>(in, out, outer, from, to, m, cols);
      default:
        return ContractLast<kTransposed, 0>(in, out, outer, from, to, m, cols);
    }
  }
  switch (from) {
    case 3:
      return ContractRows<kTransposed, 3>(in, out, outer, from, inner, to, m, cols);
    case 4:
      return ContractRows<kTransposed, 4>(in, out, outer, from, inner, to, m, cols);
    case 5:
      return ContractRows<kTransposed, 5>(in, out, outer, from, inner, to, m, cols);
    default:
      return ContractRows<kTransposed, 0>(in, out, outer, from, inner, to, m, cols);
  }
}

// Every axis of one contraction, agent 0 first: dims[i] is axis i's length
// on entry (|A_i| forward, |L_i| back) and `to[i]` its length after; the
// axes alternate between two buffers and the last writes `output`. Cloned
// for AVX2 (chosen at load time): the contractions are half of a soft backup.
template <bool kForward>
[[gnu::always_inline]] inline void ContractAxes(int agents, const int* to,
                                                const double* const* blocks, int* dims,
                                                const double* input, double* output,
                                                std::vector<double>& buffer_a,
                                                std::vector<double>& buffer_b) {
  const double* src = input;
  for (int k = 0; k < agents; ++k) {
    int outer = 1, inner = 1;
    for (int i = 0; i < k; ++i) outer *= dims[i];
    for (int i = k + 1; i < agents; ++i) inner *= dims[i];
    const int from = dims[k];
    std::vector<double>& buffer = (k % 2 == 0) ? buffer_a : buffer_b;
    double* dst = output;
    if (k + 1 < agents) {
      buffer.resize(static_cast<size_t>(outer) * to[k] * inner);
      dst = buffer.data();
    }
    ContractAxis<kForward>(src, dst, outer, from, inner, to[k], blocks[k], kForward ? to[k] : from);
    dims[k] = to[k];
    src = dst;
  }
}

__attribute__((target_clones("avx2", "default"))) void PushForwardAxes(
    int agents, const int* to, const double* const* blocks, int* dims, const double* input,
    double* output, std::vector<double>& buffer_a, std::vector<double>& buffer_b) {
  ContractAxes<true>(agents, to, blocks, dims, input, output, buffer_a, buffer_b);
}

__attribute__((target_clones("avx2", "default"))) void PullBackAxes(
    int agents, const int* to, const double* const* blocks, int* dims, const double* input,
    double* output, std::vector<double>& buffer_a, std::vector<double>& buffer_b) {
  ContractAxes<false>(agents, to, blocks, dims, input, output, buffer_a, buffer_b);
}

}  // namespace

TransitionKernel::TransitionKernel(const MarkovGame& game, const ActionClasses* classes)
    : game_(game),
      classes_(classes),
      locals_(game.num_agents()),
      action_count_(game.num_agents()),
      neighbour_count_(game.num_agents()),
      blocks_(game.num_agents()),
      dims_(game.num_agents()),
      slot_stride_(game.num_agents()) {}

void TransitionKernel::Bind(int joint_state, bool with_successors) {
  game_.DecodeState(joint_state, locals_);
  BindDecoded(with_successors);
}

void TransitionKernel::BindLocal(std::span<const int> locals) {
  std::copy(locals.begin(), locals.end(), locals_.begin());
  BindDecoded(/*with_successors=*/false);
}

void TransitionKernel::BindDecoded(bool with_successors) {
  const int n = game_.num_agents();
  int total = 1;
  int actions = 1;
  for (int i = 0; i < n; ++i) {
    neighbour_count_[i] = static_cast<int>(game_.agent(i).Neighbours(locals_[i]).size());
    if (classes_ != nullptr) {
      blocks_[i] = classes_->Block(i, locals_[i]);
      action_count_[i] = classes_->Count(i, locals_[i]);
    } else {
      blocks_[i] = game_.agent(i).NeighbourBlock(locals_[i]);
      action_count_[i] = game_.agent(i).num_actions();
    }
    total *= neighbour_count_[i];
    actions *= action_count_[i];
  }
  total_ = total;
  num_actions_ = actions;
  FindSwapSlots();
  if (!with_successors) return;
  // Successor joint indices in odometer order, agent 0 most significant.
  // Built agent by agent: each step repeats the prefix for every neighbour.
  successors_.resize(total);
  successors_[0] = 0;
  int filled = 1;
  for (int i = 0; i < n; ++i) {
    const auto around = game_.agent(i).Neighbours(locals_[i]);
    const int stride = game_.state_stride(i);
    for (int k = filled - 1; k >= 0; --k) {
      const int base = successors_[k];
      for (int m = neighbour_count_[i] - 1; m >= 0; --m) {
        successors_[k * neighbour_count_[i] + m] = base + around[m] * stride;
      }
    }
    filled *= neighbour_count_[i];
  }
}

void TransitionKernel::FindSwapSlots() {
  swap_slots_.clear();
  if (!game_.swaps_collide()) return;
  const int n = game_.num_agents();
  slot_stride_[n - 1] = 1;
  for (int i = n - 2; i >= 0; --i) slot_stride_[i] = slot_stride_[i + 1] * neighbour_count_[i + 1];
  // The neighbour digit of agent i that moves it to local state `to`, or -1.
  auto digit_of = [&](int i, int to) {
    const auto around = game_.agent(i).Neighbours(locals_[i]);
    const auto it = std::lower_bound(around.begin(), around.end(), to);
    return it != around.end() && *it == to ? static_cast<int>(it - around.begin()) : -1;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (locals_[i] == locals_[j]) continue;
      const int to_j = digit_of(i, locals_[j]);
      const int to_i = digit_of(j, locals_[i]);
      if (to_j >= 0 && to_i >= 0) AddPairSwapSlots(i, to_j, j, to_i);
    }
  }
  // Two pairs may swap in one step (four agents or more): one slot each.
  std::sort(swap_slots_.begin(), swap_slots_.end());
  swap_slots_.erase(std::unique(swap_slots_.begin(), swap_slots_.end()), swap_slots_.end());
}

void TransitionKernel::AddPairSwapSlots(int i, int digit_i, int j, int digit_j) {
  // Every slot with i's digit at j's cell and j's at i's; the others free.
  const int n = game_.num_agents();
  int digit[16] = {0};
  digit[i] = digit_i;
  digit[j] = digit_j;
  while (true) {
    int slot = 0;
    for (int m = 0; m < n; ++m) slot += digit[m] * slot_stride_[m];
    swap_slots_.push_back(slot);
    int m = n - 1;
    for (; m >= 0; --m) {
      if (m == i || m == j) continue;
      if (++digit[m] < neighbour_count_[m]) break;
      digit[m] = 0;
    }
    if (m < 0) return;
  }
}

template <bool kForward>
void TransitionKernel::Contract(const double* input, double* output) {
  const int n = game_.num_agents();
  // Axis k moves from actions A_k to neighbour slots L_k (forward) or back.
  int to[16];
  const double* blocks[16];
  for (int i = 0; i < n; ++i) {
    dims_[i] = kForward ? action_count_[i] : neighbour_count_[i];
    to[i] = kForward ? neighbour_count_[i] : action_count_[i];
    blocks[i] = blocks_[i].data();
  }
  if constexpr (kForward) {
    PushForwardAxes(n, to, blocks, dims_.data(), input, output, buffer_a_, buffer_b_);
  } else {
    PullBackAxes(n, to, blocks, dims_.data(), input, output, buffer_a_, buffer_b_);
  }
}

void TransitionKernel::PushForward(std::span<const double> action_weights, std::span<double> out) {
  Contract<true>(action_weights.data(), out.data());
}

void TransitionKernel::PullBack(std::span<const double> successor_values, std::span<double> out) {
  Contract<false>(successor_values.data(), out.data());
}

}  // namespace hush
