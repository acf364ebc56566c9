#pragma once
// Per-trial random numbers. No global RNG anywhere: every trial derives its own generator from
// (study seed, stream, trial index), so results do not depend on threads, order or shards.
// xoshiro256** seeded through SplitMix64; the distributions are written here (not <random>'s)
// so the same seed gives the same numbers with every standard library.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace needlesteer {

inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
  }
  /// The generator of one trial. `stream` separates independent uses (targets, robot noise, ...)
  /// so adding a use never shifts the numbers of another.
  static Rng for_trial(std::uint64_t study_seed, std::uint64_t stream, std::uint64_t trial_index) {
    std::uint64_t x = study_seed;
    std::uint64_t a = splitmix64(x) ^ (stream * 0xD1B54A32D192ED03ULL);
    std::uint64_t b = splitmix64(a) ^ (trial_index * 0x8CB92BA72F3D8DD7ULL);
    return Rng(splitmix64(b));
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, one value per call).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

/// Stream ids for Rng::for_trial, one per use.
namespace rng_stream {
inline constexpr std::uint64_t kTarget = 1;
inline constexpr std::uint64_t kTrajectory = 2;
inline constexpr std::uint64_t kRobotNoise = 3;
inline constexpr std::uint64_t kScene = 4;
inline constexpr std::uint64_t kDataset = 5;
}  // namespace rng_stream

}  // namespace needlesteer
