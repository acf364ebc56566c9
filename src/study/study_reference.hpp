#pragma once
#include "core/layers.hpp"
// The study-format reference (schema/study.md), generated from the same visit_fields() the
// parser uses, so the documented keys are exactly the parsed keys.
// Regenerate with: needlesteer schema > schema/study.md
#include <string>

namespace needlesteer::study {

/// Markdown: a hand-written introduction, then one table per section with every key's path,
/// type, unit, default, allowed values, meaning and the source of its default.
std::string study_reference_markdown();

}  // namespace needlesteer::study
