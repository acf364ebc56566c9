#pragma once
// Per-trial random parameters (domain randomization): any number, integer or vector of a
// trial's configuration may be written as a distribution instead of a value,
//   tissue: {material: {young_modulus: {log_uniform: [5 kPa, 50 kPa]}}}
// and each trial then draws its own value, from a generator that depends only on the trial's
// seed and the key's path (so adding a drawn key never shifts another's values, and every
// variant of a study draws the same values for the same trial). The YAML reader fills a
// ParameterDraws; apply_parameter_draws sets the drawn values into a copy of the config.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/rng.hpp"

namespace needlesteer {

enum class DrawKind {
  kUniform,     // numbers: uniform in [lo, hi]; integers: each of lo..hi equally likely; vectors: per component
  kLogUniform,  // numbers: log x uniform in [log lo, log hi] (lo > 0)
  kChoice,      // one of the listed values (numbers, integers or vectors), equally likely
  kUnitVector,  // vectors: a direction uniform on the unit sphere
};

/// One drawn key: its distribution, in SI.
struct ParameterDraw {
  DrawKind kind = DrawKind::kUniform;
  int width = 1;               // 1: a number or integer; 3: a vector
  bool integer = false;        // an integer key
  std::vector<double> values;  // uniform, log_uniform: lo (width values) then hi; choice: the options, width each
  std::string where;           // "file:line:column" of the distribution, for messages

  /// The drawn value (width numbers) from `rng`.
  std::vector<double> draw(Rng& rng) const;
};

/// One drawn value of one trial, as stored: a vector's components are "key[0]", "key[1]", "key[2]".
struct DrawnValue {
  std::string key;
  double value = 0.0;
};

/// The generator of `key`'s draw in the trial with seed `trial_seed`.
Rng parameter_rng(std::uint64_t trial_seed, const std::string& key);

/// Draws every key of `draws` for the trial with seed `trial_seed` and sets the values into the
/// fields `body` visits (paths relative to it). Returns the values in visiting order.
std::vector<DrawnValue> apply_parameter_draws(const std::function<void(ConfigVisitor&)>& body,
                                              const ParameterDraws& draws, std::uint64_t trial_seed);

}  // namespace needlesteer
