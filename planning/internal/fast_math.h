// exp and log for the hot loops of synthesis (the softmax of soft value
// iteration, the policy entropies of every CCP iteration), written without
// branches so that loops over them vectorize (std::exp and std::log are a
// library call per element).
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

// Four doubles, as GCC's vector extension (AVX2 in a target_clones("avx2")
// function, two SSE2 halves otherwise).
typedef double Double4 __attribute__((vector_size(32)));
typedef std::uint64_t Bits4 __attribute__((vector_size(32)));

// ExpNonPositive of four values at once: the same operations lane by lane,
// so each lane equals ExpNonPositive of its value. (By reference: a vector
// passed by value would change the ABI between the AVX2 and default clones.)
[[gnu::always_inline]] inline void ExpNonPositive4(const Double4& x, Double4& out) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2High = 6.93147180369123816490e-01;
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  constexpr double kShift = 0x1.8p52;
  const Double4 clamped = x > -708.0 ? x : Double4{} - 708.0;
  const Double4 shifted = clamped * kLog2e + kShift;
  const Bits4 bits = __builtin_bit_cast(Bits4, shifted);
  const Double4 k = shifted - kShift;
  const Double4 r = (clamped - k * kLn2High) - k * kLn2Low;
  const Double4 r2 = r * r;
  const Double4 r4 = r2 * r2;
  const Double4 r8 = r4 * r4;
  const Double4 p01 = 1.0 + r;
  const Double4 p23 = 0.5 + r * (1.0 / 6.0);
  const Double4 p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const Double4 p67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const Double4 p89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const Double4 p1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const Double4 p1213 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const Double4 p0123 = p01 + r2 * p23;
  const Double4 p4567 = p45 + r2 * p67;
  const Double4 p891011 = p89 + r2 * p1011;
  const Double4 low = p0123 + r4 * p4567;
  const Double4 high = p891011 + r4 * p1213;
  const Double4 p = low + r8 * high;
  const Double4 scale = __builtin_bit_cast(Double4, (bits + 1023) << 52);
  out = p * scale;
}

// log(x) for normal x > 0 (x >= DBL_MIN), within a few ulp of std::log.
// x = 2^e m with m in [sqrt(1/2), sqrt(2)); log m = 2 atanh(s), s = (m-1)/(m+1),
// |s| <= 0.172, by its odd series to s^21 (the remainder is below 1e-17).
inline double LogPositive(double x) {
  constexpr double kLn2High = 6.93147180369123816490e-01;
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  constexpr std::uint64_t kMantissa = (std::uint64_t{1} << 52) - 1;
  constexpr std::uint64_t kOne = 0x3ff0000000000000;    // bits of 1.0
  constexpr std::uint64_t kSqrt2 = 0x3ff6a09e667f3bcd;  // bits of sqrt(2)
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  std::uint64_t mantissa = (bits & kMantissa) | kOne;  // m in [1, 2)
  // m >= sqrt(2): halve m (one less in its exponent field), add one to e.
  const std::uint64_t above = mantissa >= kSqrt2 ? 1 : 0;
  mantissa -= above << 52;
  // e as a double: the exponent field placed in the mantissa of 2^52.
  const std::uint64_t field = (bits >> 52) + above;
  const double e = std::bit_cast<double>(0x4330000000000000 | field) - (0x1p52 + 1023.0);
  const double m = std::bit_cast<double>(mantissa);
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  // 1 + z/3 + z^2/5 + ... + z^10/21 by Estrin's scheme.
  const double z2 = z * z;
  const double z4 = z2 * z2;
  const double z8 = z4 * z4;
  const double q01 = 1.0 + z * (1.0 / 3.0);
  const double q23 = 1.0 / 5.0 + z * (1.0 / 7.0);
  const double q45 = 1.0 / 9.0 + z * (1.0 / 11.0);
  const double q67 = 1.0 / 13.0 + z * (1.0 / 15.0);
  const double q89 = 1.0 / 17.0 + z * (1.0 / 19.0);
  const double q0123 = q01 + z2 * q23;
  const double q4567 = q45 + z2 * q67;
  const double q8910 = q89 + z2 * (1.0 / 21.0);
  const double series = (q0123 + z4 * q4567) + z8 * q8910;
  return e * kLn2High + (e * kLn2Low + 2.0 * s * series);
}

}  // namespace hush::internal
