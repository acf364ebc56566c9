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

TEST(Rng, KnownFirstValuesArePublishedOnes) {
  // SplitMix64 from 0, published first outputs (Vigna's splitmix64.c; the state Rng(0) seeds).
  std::uint64_t x = 0;
  EXPECT_EQ(splitmix64(x), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(x), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(splitmix64(x), 0x06C45D188009454FULL);
  EXPECT_EQ(splitmix64(x), 0xF88BB8A8724C81ECULL);
  // xoshiro256** 1.0 from that state: the first outputs of Blackman and Vigna's reference
  // algorithm (xoshiro256starstar.c), from a Python transcription of it that reproduces the
  // published outputs from the state {1, 2, 3, 4} (11520, 0, 1509978240, 1215971899390074240);
  // other xoshiro256** ports seeded through SplitMix64(0) pin the same values. Not a value this
  // generator made itself: a change of the generator or of its seeding fails here.
  Rng r(0);
  EXPECT_EQ(r.next_u64(), 11091344671253066420ULL);  // 0x99EC5F36CB75F2B4
  EXPECT_EQ(r.next_u64(), 13793997310169335082ULL);  // 0xBF6E1F784956452A
  EXPECT_EQ(r.next_u64(), 1900383378846508768ULL);   // 0x1A5F849D4933E6E0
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
