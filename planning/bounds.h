// Lower bounds on the reach-avoid probability under communication loss,
// paper section 7. Inputs: C = total correlation (or its bound C-bar, nats),
// v = v_full, l = l_full (expected length with full communication), p =
// per-step probability of permanent loss (Theorem 2), q = per-step dropout
// probability (Theorem 3). Each bound is clamped to [0, v].
#pragma once

#include <algorithm>
#include <cmath>

namespace hush {

// Theorem 1: any history-dependent availability, v - sqrt(1 - exp(-C)).
inline double ImaginaryPlayBound(double c, double v) {
  return std::clamp(v - std::sqrt(1.0 - std::exp(-c)), 0.0, v);
}

// Theorem 2: loss at a geometric time with parameter p.
inline double GeometricLossBound(double c, double v, double l, double p) {
  const double by_length = v > 0.0 ? v * std::pow(1.0 - p, l / v) : 0.0;
  return std::clamp(std::max(v - std::sqrt(1.0 - std::exp(-c)), by_length), 0.0, v);
}

// Theorem 3: intermittent communication, Bernoulli dropout q per step.
inline double IntermittentBound(double c, double v, double l, double q) {
  const double by_length = v > 0.0 ? v * std::pow(1.0 - q, l / v) : 0.0;
  return std::clamp(std::max(v - std::sqrt(1.0 - std::exp(-q * c)), by_length), 0.0, v);
}

}  // namespace hush
