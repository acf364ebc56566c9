#pragma once
#include "core/layers.hpp"
// Reading a YAML input file (a study, a training file) into a tree, with errors as InputErrors.
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace needlesteer::io {

/// Offset of the first byte that is not part of well-formed UTF-8 (no overlong forms, no
/// surrogates, nothing above U+10FFFF), or std::string_view::npos when the text is UTF-8.
std::size_t first_invalid_utf8(std::string_view text);

/// YAML::Load; a syntax error is an InputError "file:line:column: malformed YAML: ...", and so
/// is text that is not UTF-8 (the study's strings go into the database's TEXT columns).
YAML::Node parse_yaml(const std::string& text, const std::string& file);

}  // namespace needlesteer::io
