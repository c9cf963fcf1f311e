#include "planning/transition_kernel.h"

#include <algorithm>

namespace hush {
namespace {

// The general axis of ContractAxis (inner > 1); kInner > 0 fixes its length.
template <bool kTransposed, int kInner>
void ContractInner(const double* __restrict__ in, double* __restrict__ out, int outer, int from,
                   int inner_length, int to, const double* __restrict__ m, int cols) {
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
void ContractLast(const double* __restrict__ in, double* __restrict__ out, int outer,
                  int from_length, int to_length, const double* __restrict__ m, int cols) {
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
void ContractAxis(const double* __restrict__ in, double* __restrict__ out, int outer, int from,
                  int inner, int to, const double* __restrict__ m, int cols) {
  if (inner == 1) {
    switch (kTransposed ? to : from) {
      case 2:
        return ContractLast<kTransposed, 2>(in, out, outer, from, to, m, cols);
      case 3:
        return ContractLast<kTransposed, 3>(in, out, outer, from, to, m, cols);
      case 4:
        return ContractLast<kTransposed, 4>(in, out, outer, from, to, m, cols);
      case 5:
        return ContractLast<kTransposed, 5>(in, out, outer, from, to, m, cols);
      default:
        return ContractLast<kTransposed, 0>(in, out, outer, from, to, m, cols);
    }
  }
  std::fill(out, out + static_cast<size_t>(outer) * to * inner, 0.0);
  // Short inner axes get a compile-time length, so the innermost loop unrolls.
  switch (inner) {
    case 2:
      return ContractInner<kTransposed, 2>(in, out, outer, from, inner, to, m, cols);
    case 3:
      return ContractInner<kTransposed, 3>(in, out, outer, from, inner, to, m, cols);
    case 4:
      return ContractInner<kTransposed, 4>(in, out, outer, from, inner, to, m, cols);
    case 5:
      return ContractInner<kTransposed, 5>(in, out, outer, from, inner, to, m, cols);
    default:
      return ContractInner<kTransposed, 0>(in, out, outer, from, inner, to, m, cols);
  }
}

}  // namespace

TransitionKernel::TransitionKernel(const MarkovGame& game)
    : game_(game),
      locals_(game.num_agents()),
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
  for (int i = 0; i < n; ++i) {
    neighbour_count_[i] = static_cast<int>(game_.agent(i).Neighbours(locals_[i]).size());
    blocks_[i] = game_.agent(i).NeighbourBlock(locals_[i]);
    total *= neighbour_count_[i];
  }
  total_ = total;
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
  // Axis k moves from actions A_k to neighbour slots L_k (forward) or back,
  // one agent at a time; the buffers alternate and the last axis writes out.
  std::vector<int>& dims = dims_;
  for (int i = 0; i < n; ++i) {
    dims[i] = kForward ? game_.agent(i).num_actions() : neighbour_count_[i];
  }
  const double* src = input;
  for (int k = 0; k < n; ++k) {
    int outer = 1, inner = 1;
    for (int i = 0; i < k; ++i) outer *= dims[i];
    for (int i = k + 1; i < n; ++i) inner *= dims[i];
    const int from = dims[k];
    const int to = kForward ? neighbour_count_[k] : game_.agent(k).num_actions();
    std::vector<double>& buffer = (k % 2 == 0) ? buffer_a_ : buffer_b_;
    double* dst = output;
    if (k + 1 < n) {
      buffer.resize(static_cast<size_t>(outer) * to * inner);
      dst = buffer.data();
    }
    ContractAxis<kForward>(src, dst, outer, from, inner, to, blocks_[k].data(),
                           kForward ? to : from);
    dims[k] = to;
    src = dst;
  }
}

void TransitionKernel::PushForward(std::span<const double> action_weights, std::span<double> out) {
  Contract<true>(action_weights.data(), out.data());
}

void TransitionKernel::PullBack(std::span<const double> successor_values, std::span<double> out) {
  Contract<false>(successor_values.data(), out.data());
}

}  // namespace hush
