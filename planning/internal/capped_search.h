// The length cap of an entropy-regularized program by its Lagrange
// multiplier: max c x + w H s.t. l <= cap, solved as max (c - lambda L) x + w H
// for the lambda at which l = cap (or lambda = 0 when the cap does not bind).
// One search for both fast paths (the dense and the streamed programs), on
// whatever solution type their solver returns.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "planning/soft_bellman.h"

namespace hush::internal {

// Newton steps of a trial of the search: near the critical multiplier l grows
// without bound and Newton slows down, so a trial that has not converged by
// then counts as too long.
inline constexpr int kTrialSteps = 12;

// How the search proceeds. The dense path keeps the defaults (its figures
// are the paper's worlds' to the last bit); the streamed one, whose trials
// cost seconds, takes fewer.
struct CappedSearchOptions {
  // Newton steps of the first solve (no multiplier): a free solve that has not
  // converged by then counts as too long, and the search starts.
  int free_steps = kTrialSteps;
  // Regula falsi on log(l / cap) instead of 1/cap - 1/l, bisecting while the
  // lower end is too long to measure. l(lambda) falls by orders of magnitude
  // near the multiplier (four agents on 16 cells: 6,756 at 0, 20 at 0.681,
  // 3.1 beyond 1), which log l follows nearly linearly.
  bool log_secant = false;
};

template <typename Solution>
bool Usable(const Solution& s) {
  return s.status == SolveStatus::kConverged && !s.visits.empty();
}

// solve(lambda, warm, max_steps) solves the program with the length cost
// shifted by lambda (max_steps -1: the solver's own limit) and reports the
// unshifted objective; length(s) is l of a solution; top() bounds c from
// above. Sets *lambda_out to the multiplier and *solves_out to the solves.
// The answer is always a converged solution with l <= cap, or the failure.
template <typename Solution, typename Solve, typename Length, typename Top>
Solution CappedSearch(Solve&& solve, Length&& length, Top&& top, double weight, int num_actions,
                      std::optional<double> max_length, const Solution* warm, double* lambda_out,
                      int* solves_out, const CappedSearchOptions& search = {}) {
  *lambda_out = 0.0;
  *solves_out = 1;
  // Without a binding cap the multiplier is zero.
  if (!max_length) return solve(0.0, warm, -1);
  Solution free = solve(0.0, warm, search.free_steps);
  const double cap = *max_length;
  if (Usable(free) && length(free) <= cap) return free;

  // An upper multiplier that makes every step cost more than it can earn.
  double hi = top() + weight * std::log(static_cast<double>(num_actions)) + 1.0;
  Solution high = solve(hi, warm, -1);
  int solves = 2;
  while (!(Usable(high) && length(high) <= cap) && solves < 60) {
    hi *= 2.0;
    high = solve(hi, &high, -1);
    ++solves;
  }
  *solves_out = solves;
  *lambda_out = hi;
  if (!Usable(high)) return high;

  // Illinois (safeguarded regula falsi) on g(lambda) = 1/cap - 1/l(lambda),
  // which decreases in lambda and stays finite where the program is unbounded
  // (l = inf there, g = 1/cap), so no trial is wasted on blind bisection.
  constexpr double kTooLong = std::numeric_limits<double>::infinity();
  auto gap = [&](const Solution& s) {
    if (search.log_secant) return Usable(s) ? std::log(length(s) / cap) : kTooLong;
    return Usable(s) ? 1.0 / cap - 1.0 / length(s) : 1.0 / cap;
  };
  double lo = 0.0;
  double g_lo = gap(free);
  double g_hi = gap(high);
  Solution best = high;
  int side = 0;
  for (int round = 0; round < 100; ++round) {
    double trial = g_lo == kTooLong ? 0.5 * (lo + hi) : hi - g_hi * (hi - lo) / (g_hi - g_lo);
    if (!(trial > lo && trial < hi)) trial = 0.5 * (lo + hi);
    Solution attempt = solve(trial, &best, kTrialSteps);
    ++solves;
    const double g = gap(attempt);
    if (Usable(attempt) && std::abs(length(attempt) - cap) <= 1e-10 * cap) {
      best = std::move(attempt);
      hi = trial;
      break;
    }
    if (g > 0.0) {
      lo = trial;
      g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = trial;
      g_hi = g;
      best = std::move(attempt);
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
    if (hi - lo <= 1e-14 * std::max(1.0, hi)) break;
  }
  *solves_out = solves;
  *lambda_out = hi;
  return best;
}

}  // namespace hush::internal
