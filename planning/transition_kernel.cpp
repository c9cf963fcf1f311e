#include "planning/transition_kernel.h"

#include <algorithm>

namespace hush {
namespace {

// out[o][j][i] = sum_l matrix(j, l) * in[o][l][i], where matrix(j, l) is
// m[j * cols + l] or, transposed, m[l * cols + j]. The sizes are small (a
// grid agent has 5 actions and at most 5 neighbours), so the loops are
// ordered for contiguous access and carry no zero tests.
template <bool kTransposed>
void ContractAxis(const double* __restrict__ in, double* __restrict__ out, int outer, int from,
                  int inner, int to, const double* __restrict__ m, int cols) {
  if (inner == 1 && !kTransposed) {
    // The last axis, matrix rows contiguous: one dot product per output.
    for (int o = 0; o < outer; ++o) {
      const double* src = in + static_cast<size_t>(o) * from;
      double* dst = out + static_cast<size_t>(o) * to;
      for (int j = 0; j < to; ++j) {
        const double* row = m + j * cols;
        double sum = 0.0;
        for (int l = 0; l < from; ++l) sum += row[l] * src[l];
        dst[j] = sum;
      }
    }
    return;
  }
  std::fill(out, out + static_cast<size_t>(outer) * to * inner, 0.0);
  if (inner == 1) {
    // The last axis, matrix columns contiguous: axpy with each input.
    for (int o = 0; o < outer; ++o) {
      const double* src = in + static_cast<size_t>(o) * from;
      double* dst = out + static_cast<size_t>(o) * to;
      for (int l = 0; l < from; ++l) {
        const double x = src[l];
        const double* column = m + l * cols;
        for (int j = 0; j < to; ++j) dst[j] += column[j] * x;
      }
    }
    return;
  }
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

}  // namespace

TransitionKernel::TransitionKernel(const MarkovGame& game)
    : game_(game),
      locals_(game.num_agents()),
      neighbour_count_(game.num_agents()),
      blocks_(game.num_agents()),
      dims_(game.num_agents()) {}

void TransitionKernel::Bind(int joint_state, bool with_successors) {
  const int n = game_.num_agents();
  game_.DecodeState(joint_state, locals_);
  int total = 1;
  for (int i = 0; i < n; ++i) {
    neighbour_count_[i] = static_cast<int>(game_.agent(i).Neighbours(locals_[i]).size());
    blocks_[i] = game_.agent(i).NeighbourBlock(locals_[i]);
    total *= neighbour_count_[i];
  }
  total_ = total;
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
