#pragma once
#include "core/layers.hpp"
// Checks that involve several keys, which no single key's bounds can express.
#include <string>

#include "control/trial_config.hpp"

namespace needlesteer::study {

/// Throws InputError(where, "<scope>: key (value) must ... key (value)") on the first
/// inconsistent pair. `scope` names the variant in messages ("variant 'iso'").
void check_cross_fields(const TrialConfig& c, const std::string& where, const std::string& scope);

}  // namespace needlesteer::study
