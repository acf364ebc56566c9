#pragma once
#include "core/layers.hpp"
// `--set key.path=value` items: a key path into the study (study.*, tissue.*, ..., or
// variants.<name>.* for one variant) and a value read as YAML ("8 kPa", "[0, 1, 0]", "true").
// An item becomes a one-key YAML tree that the ordinary reader applies, so it gets the same
// checks (unknown keys with suggestions, types, units, bounds) as the file.
#include <string>

#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"

namespace needlesteer::study {

struct SetItem {
  std::string text;     // as given on the command line
  std::string variant;  // empty: the base study; else the variant it applies to
  std::string path;     // key path below its scope: "tissue.material.young_modulus"
  YAML::Node tree;      // {tissue: {material: {young_modulus: <value>}}}

  /// Message source for the reader (no file positions).
  YamlSource source() const { return {"--set '" + text + "'", false}; }
};

/// Parses "key.path=value". Throws InputError on a malformed item.
SetItem parse_set_item(const std::string& item);

}  // namespace needlesteer::study
