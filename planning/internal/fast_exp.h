// exp for the softmax of soft value iteration, written so that loops over it
// vectorize (std::exp is a library call per element). Arguments are
// (Q - max Q) / w <= 0.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

namespace hush::internal {

// exp(x) for x <= 0, within a few ulp of std::exp; below -708 it returns
// exp(-708) = 3.3e-308, a term that leaves every softmax sum (>= 1) unchanged.
// Branch free, so that loops vectorize (needs -fno-trapping-math, which
// hush_planning sets: nothing in hush reads floating-point exception flags).
inline double ExpNonPositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  // ln 2 split so that k * kLn2High is exact for |k| <= 2^11 (Cody and Waite).
  constexpr double kLn2High = 6.93147180369123816490e-01;
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  // Adding 1.5 * 2^52 rounds to an integer held in the low mantissa bits.
  constexpr double kShift = 0x1.8p52;
  const double clamped = std::max(x, -708.0);
  const double shifted = clamped * kLog2e + kShift;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(shifted);
  const double k = shifted - kShift;
  // exp(x) = 2^k exp(r), |r| <= ln(2) / 2.
  const double r = (clamped - k * kLn2High) - k * kLn2Low;
  // Taylor polynomial of degree 13 (the remainder is below 1e-17), evaluated
  // by Estrin's scheme: a short dependency chain, so the loop is not latency
  // bound.
  const double r2 = r * r;
  const double r4 = r2 * r2;
  const double r8 = r4 * r4;
  const double p01 = 1.0 + r;
  const double p23 = 0.5 + r * (1.0 / 6.0);
  const double p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const double p67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const double p89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const double p1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const double p1213 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double p0123 = p01 + r2 * p23;
  const double p4567 = p45 + r2 * p67;
  const double p891011 = p89 + r2 * p1011;
  const double low = p0123 + r4 * p4567;
  const double high = p891011 + r4 * p1213;
  const double p = low + r8 * high;
  // 2^k from the integer in the low bits: exponent field k + 1023 (k >= -1022).
  const double scale = std::bit_cast<double>((bits + 1023) << 52);
  return p * scale;
}

}  // namespace hush::internal
