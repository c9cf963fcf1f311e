#pragma once

#include <span>
#include <vector>

namespace hush {

template <typename Visit>
void ForEachJointNeighbour(const MarkovGame& game, int joint_state, std::vector<int>& scratch,
                           Visit&& visit) {
  const int n = game.num_agents();
  scratch.assign(2 * n, 0);  // [0, n): local states, [n, 2n): odometer digits
  game.DecodeState(joint_state, std::span<int>(scratch.data(), n));
  std::vector<std::span<const int>> around(n);
  for (int i = 0; i < n; ++i) around[i] = game.agent(i).Neighbours(scratch[i]);
  int* digit = scratch.data() + n;
  int to[16];
  const std::span<const int> from(scratch.data(), n);
  while (true) {
    int next = 0;
    for (int i = 0; i < n; ++i) {
      to[i] = around[i][digit[i]];
      next += to[i] * game.state_stride(i);
    }
    // A step that swaps two agents ends in a collision, never in `next`.
    if (!game.IsSwapCollision(from, {to, static_cast<size_t>(n)})) visit(next);
    int i = n - 1;
    while (i >= 0 && ++digit[i] == static_cast<int>(around[i].size())) digit[i--] = 0;
    if (i < 0) return;
  }
}

}  // namespace hush
