#pragma once
#include "core/layers.hpp"
// Typed config -> YAML: every key with its value in SI, numbers in the shortest text that reads
// back to the same double, so parsing the output gives the identical config. A comment after a
// quantity names its SI unit. Deterministic: the same config always gives the same bytes.
#include <map>
#include <string>

#include "io/yaml_reader.hpp"

namespace needlesteer::io {

/// "key.path" -> value text of every leaf (as written, without the unit comment).
using FlatValues = std::map<std::string, std::string>;

/// The fields visited by `body` as block YAML indented by `indent` spaces. With `baseline`,
/// only leaves whose text differs from the baseline's at the same path are written (and only
/// sections holding such a leaf). `flat`, when given, receives every leaf visited.
std::string write_yaml(const VisitBody& body, int indent = 0, const FlatValues* baseline = nullptr,
                       FlatValues* flat = nullptr);

}  // namespace needlesteer::io
