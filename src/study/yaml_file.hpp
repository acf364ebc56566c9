#pragma once
// Reading a YAML input file (a study, a training file) into a tree, with errors as InputErrors.
#include <filesystem>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace needlesteer {

/// The file's bytes. Throws InputError(file, "cannot read the <what>").
std::string read_input_file(const std::filesystem::path& file, std::string_view what);

/// YAML::Load; a syntax error is an InputError "file:line:column: malformed YAML: ...".
YAML::Node parse_yaml(const std::string& text, const std::string& file);

}  // namespace needlesteer
