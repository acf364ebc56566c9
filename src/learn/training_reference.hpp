#pragma once
#include "core/layers.hpp"
// The training-file reference (schema/train.md), generated from the same visit_fields() the
// loader reads, so the documented keys are exactly the parsed keys.
// Regenerate with: needlesteer train --reference > schema/train.md
#include <string>

namespace needlesteer::learn {

/// Markdown: a hand-written introduction, then one table per section with every key's path,
/// type, unit, default, allowed values, meaning and the source of its default.
std::string training_reference_markdown();

}  // namespace needlesteer::learn
