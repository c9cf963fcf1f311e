// ParallelForStates: ParallelFor (base/parallel.h) over the joint states of a
// sweep of the planner (a soft backup, a chain fill, a value-iteration sweep),
// with enough state-action pairs per thread to pay for the hand-off.
#pragma once

#include <algorithm>
#include <utility>

#include "base/parallel.h"

namespace hush::internal {

// The fewest state-action pairs of a sweep (a soft backup, a chain fill, a
// value-iteration sweep) worth handing to one more thread: below it the pool
// hand-off costs more than the thread saves (bench/RESULTS.md).
inline constexpr long long kPairsPerThread = 16384;

// ParallelFor over `states` states of `actions` actions each, with at least
// kPairsPerThread state-action pairs per thread.
template <typename Body>
void ParallelForStates(long long states, int actions, int threads, Body&& body) {
  ParallelFor(states, threads, std::max(1LL, kPairsPerThread / std::max(1, actions)),
              std::forward<Body>(body));
}

}  // namespace hush::internal
