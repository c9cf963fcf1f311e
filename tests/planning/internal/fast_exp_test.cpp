#include "planning/internal/fast_exp.h"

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

}  // namespace
}  // namespace hush::internal
