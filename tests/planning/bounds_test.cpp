#include "planning/bounds.h"

#include <gtest/gtest.h>

#include <random>

namespace hush {
namespace {

TEST(Bounds, NeverExceedFullCommunicationValue) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const double v = unit(rng);
    const double c = 30.0 * unit(rng) * unit(rng);
    const double l = 1.0 + 50.0 * unit(rng);
    const double p = unit(rng);
    const double q = unit(rng);
    for (double bound : {ImaginaryPlayBound(c, v), GeometricLossBound(c, v, l, p),
                         IntermittentBound(c, v, l, q)}) {
      ASSERT_LE(bound, v + 1e-15);
      ASSERT_GE(bound, 0.0);
    }
  }
}

TEST(Bounds, TightAtZeroCorrelationOrZeroDropout) {
  EXPECT_DOUBLE_EQ(ImaginaryPlayBound(0.0, 0.9), 0.9);
  EXPECT_DOUBLE_EQ(IntermittentBound(5.0, 0.9, 12.0, 0.0), 0.9);
  EXPECT_DOUBLE_EQ(GeometricLossBound(5.0, 0.9, 12.0, 0.0), 0.9);
  // Theorem 3 at q: v - sqrt(1 - exp(-q C)) against v (1 - q)^(l / v).
  const double v = 0.96, c = 2.44, l = 10.8, q = 0.3;
  const double expected =
      std::max(v - std::sqrt(1.0 - std::exp(-q * c)), v * std::pow(1 - q, l / v));
  EXPECT_DOUBLE_EQ(IntermittentBound(c, v, l, q), expected);
  // Larger correlation never raises a bound.
  EXPECT_GE(ImaginaryPlayBound(1.0, 0.9), ImaginaryPlayBound(2.0, 0.9));
}

}  // namespace
}  // namespace hush
