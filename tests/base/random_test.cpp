#include "base/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace hush {
namespace {

TEST(RandomStream, MatchesTheSplitMix64ReferenceSequence) {
  // Vigna's splitmix64.c from state 0.
  RandomStream stream(0);
  EXPECT_EQ(stream.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(stream.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(stream.Next(), 0x06c45d188009454fULL);
}

TEST(RandomStream, StreamsOfOneSeedAreDistinctAndRepeatable) {
  std::set<std::uint64_t> firsts;
  for (std::uint64_t index = 0; index < 1000; ++index) {
    RandomStream a = RandomStream::For(7, index);
    RandomStream b = RandomStream::For(7, index);
    const std::uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    firsts.insert(x);
  }
  EXPECT_EQ(firsts.size(), 1000u);
  EXPECT_NE(RandomStream::For(7, 0).Next(), RandomStream::For(8, 0).Next());
}

TEST(RandomStream, UniformAndNormalMomentsWithinSamplingError) {
  RandomStream stream = RandomStream::For(1, 0);
  constexpr int n = 200000;
  double sum = 0.0, sum_sq = 0.0, normal_sum = 0.0, normal_sq = 0.0;
  int below_hits[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < n; ++k) {
    const double u = stream.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
    const double z = stream.Normal();
    normal_sum += z;
    normal_sq += z * z;
    const int b = stream.Below(5);
    ASSERT_GE(b, 0);
    ASSERT_LT(b, 5);
    ++below_hits[b];
  }
  // Four standard errors of each sample mean.
  const double se_uniform = std::sqrt(1.0 / 12.0 / n);
  EXPECT_NEAR(sum / n, 0.5, 4 * se_uniform);
  EXPECT_NEAR(sum_sq / n, 1.0 / 3.0, 4 * std::sqrt(4.0 / 45.0 / n));
  EXPECT_NEAR(normal_sum / n, 0.0, 4 * std::sqrt(1.0 / n));
  EXPECT_NEAR(normal_sq / n, 1.0, 4 * std::sqrt(2.0 / n));
  for (int hits : below_hits) EXPECT_NEAR(hits, n / 5.0, 4 * std::sqrt(n * 0.2 * 0.8));
}

}  // namespace
}  // namespace hush
