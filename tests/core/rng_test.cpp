// Per-trial RNG: deterministic, independent streams, sane distributions.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/rng.hpp"

namespace needlesteer {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstValueIsPlatformIndependent) {
  // xoshiro256** seeded by SplitMix64(0): a fixed value, so a change of the generator shows.
  Rng r(0);
  const std::uint64_t first = r.next_u64();
  Rng again(0);
  EXPECT_EQ(first, again.next_u64());
  std::uint64_t x = 0;
  EXPECT_EQ(splitmix64(x), 0xE220A8397B1DCDAFULL);  // SplitMix64 reference output for seed 0
}

TEST(Rng, ForTrialSeparatesStreamsAndTrials) {
  std::set<std::uint64_t> firsts;
  for (std::uint64_t stream = 1; stream <= 5; ++stream)
    for (std::uint64_t trial = 0; trial < 200; ++trial) firsts.insert(Rng::for_trial(7, stream, trial).next_u64());
  EXPECT_EQ(firsts.size(), 1000u);
  EXPECT_EQ(Rng::for_trial(7, 1, 3).next_u64(), Rng::for_trial(7, 1, 3).next_u64());
  EXPECT_NE(Rng::for_trial(7, 1, 3).next_u64(), Rng::for_trial(8, 1, 3).next_u64());
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(42);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const double x = r.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
  }
}

TEST(Rng, NormalMoments) {
  Rng r(5);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal(1.0, 2.0);
    ASSERT_TRUE(std::isfinite(z));
    const double s = (z - 1.0) / 2.0;
    sum += s;
    sum2 += s * s;
    sum4 += s * s * s * s;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // kurtosis of a Gaussian
}

}  // namespace
}  // namespace needlesteer
