#pragma once
#include "core/layers.hpp"
// `variants: - sweep: {...}`: one entry that generates variants over the cartesian product of
// named axes. A `set` entry ties a key to an axis (`r`), or to the base value scaled by it
// (`base * r`, `base / r`), so that values that must agree (a controller's belief factor and
// the world value it believes) come from one number. schema/study.md, "Sweeps", is the user's
// description.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "control/trial_config.hpp"
#include "io/yaml_reader.hpp"

namespace needlesteer::study {

struct SweptVariant {
  std::string name;
  TrialConfig config;
};

/// The variants `sweep` (the value of a variants[] entry's `sweep` key) generates over `base`,
/// first axis outermost. `path` prefixes key paths in messages ("variants[3].sweep.").
std::vector<SweptVariant> expand_sweep(const YAML::Node& sweep, const YamlSource& source, const TrialConfig& base,
                                       const std::string& path);

}  // namespace needlesteer::study
