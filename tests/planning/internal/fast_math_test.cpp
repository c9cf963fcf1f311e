#include "planning/internal/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace hush::internal {
namespace {

// Relative error in units of the last place of std::exp's result.
double UlpError(double x) {
  const double exact = std::exp(x);
  const double ulp = std::nextafter(exact, 2.0 * exact + 1.0) - exact;
  return std::abs(ExpNonPositive(x) - exact) / ulp;
}

TEST(FastExp, WithinFourUlpOfStdExpOnTheWholeRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-708.0, 0.0);
  std::uniform_real_distribution<double> near_zero(-1.0, 0.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    worst = std::max(worst, UlpError(wide(rng)));
    worst = std::max(worst, UlpError(near_zero(rng)));
  }
  EXPECT_LE(worst, 4.0);
}

TEST(FastExp, ExactPointsAndRangeReductionBoundaries) {
  EXPECT_EQ(ExpNonPositive(0.0), 1.0);
  EXPECT_EQ(ExpNonPositive(-0.0), 1.0);
  // Around half-integer multiples of ln 2 the reduction switches k.
  for (int k = 0; k < 1020; ++k) {
    const double edge = -(k + 0.5) * std::log(2.0);
    for (double x : {std::nextafter(edge, 0.0), edge, std::nextafter(edge, -1e300)}) {
      EXPECT_LE(UlpError(x), 4.0) << "x = " << x;
    }
  }
}

TEST(FastExp, ClampsBelowMinus708AndKeepsNaN) {
  const double floor = ExpNonPositive(-708.0);
  EXPECT_GT(floor, 0.0);
  EXPECT_LT(floor, 3.4e-308);
  EXPECT_EQ(ExpNonPositive(-709.0), floor);
  EXPECT_EQ(ExpNonPositive(-1e300), floor);
  EXPECT_EQ(ExpNonPositive(-std::numeric_limits<double>::infinity()), floor);
  EXPECT_TRUE(std::isnan(ExpNonPositive(std::numeric_limits<double>::quiet_NaN())));
}

TEST(FastExp, VectorizedLoopMatchesScalarCalls) {
  std::vector<double> xs(1001);
  for (size_t k = 0; k < xs.size(); ++k) xs[k] = -0.7 * static_cast<double>(k);
  std::vector<double> ys(xs.size());
  for (size_t k = 0; k < xs.size(); ++k) ys[k] = ExpNonPositive(xs[k]);
  for (size_t k = 0; k < xs.size(); ++k) {
    volatile double x = xs[k];
    EXPECT_EQ(ys[k], ExpNonPositive(x)) << "x = " << xs[k];
  }
}

double LogUlpError(double x) {
  const double exact = std::log(x);
  if (exact == 0.0) return LogPositive(x) == 0.0 ? 0.0 : 1e300;
  const double ulp = std::abs(std::nextafter(exact, 2.0 * exact) - exact);
  return std::abs(LogPositive(x) - exact) / ulp;
}

TEST(FastLog, WithinFourUlpOfStdLogOnNormalNumbers) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-1022.0, 1023.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    worst = std::max(worst, LogUlpError(std::exp2(exponent(rng))));
    // Probabilities, and values near 1 where log is small.
    worst = std::max(worst, LogUlpError(std::max(unit(rng), 1e-300)));
    worst = std::max(worst, LogUlpError(1.0 + (unit(rng) - 0.5) * 1e-3));
  }
  EXPECT_LE(worst, 4.0);
}

TEST(FastLog, ExactPointsAndMantissaSplit) {
  EXPECT_EQ(LogPositive(1.0), 0.0);
  EXPECT_NEAR(LogPositive(2.0), std::log(2.0), 1e-16);
  EXPECT_NEAR(LogPositive(std::numeric_limits<double>::min()), -708.39641853226410622, 1e-12);
  EXPECT_NEAR(LogPositive(std::numeric_limits<double>::max()), 709.78271289338399678, 1e-12);
  // Either side of sqrt(2), where the mantissa is halved.
  const double root = std::sqrt(2.0);
  for (double x : {std::nextafter(root, 0.0), root, std::nextafter(root, 2.0)}) {
    EXPECT_LE(LogUlpError(x), 4.0) << "x = " << x;
    EXPECT_LE(LogUlpError(x / 1024.0), 4.0) << "x = " << x / 1024.0;
  }
}

}  // namespace
}  // namespace hush::internal
