#pragma once
#include "core/layers.hpp"
// YAML -> typed config: a ConfigVisitor that reads a yaml-cpp mapping into any struct with
// visit_fields(). Keys present overwrite the struct's values, missing keys keep them, so the
// same reader applies the file, a variant's overrides and `--set` items in turn.
// Every error is an InputError "file:line:column: key.path: what; expected ...".
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/config.hpp"

namespace needlesteer::io {

/// Where nodes come from, for messages.
struct YamlSource {
  std::string name;           // the file path, or "--set 'k=v'"
  bool has_positions = true;  // false for nodes built in code (their marks mean nothing)
};

using VisitBody = std::function<void(ConfigVisitor&)>;

/// Reads mapping `node` into the fields visited by `body`. `path` prefixes the key paths in
/// messages ("variants[2]."); `skipped` keys are accepted but not read (the caller reads them).
/// A null node (an empty section) changes nothing.
void apply_yaml(const YAML::Node& node, const YamlSource& source, const VisitBody& body, const std::string& path = "",
                const std::vector<std::string>& skipped = {});

/// "file:line:column" of a node (1-based), or the source name when there is no position.
std::string yaml_where(const YAML::Node& node, const YamlSource& source);

/// How messages name what a node is: "a mapping", "a list", "no value", "'text'".
std::string yaml_kind_name(const YAML::Node& node);

/// The keys `body` visits at its own level, in visiting order.
std::vector<std::string> config_keys(const VisitBody& body);

}  // namespace needlesteer::io
