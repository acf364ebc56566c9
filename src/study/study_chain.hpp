#pragma once
#include "core/layers.hpp"
// Study inheritance: a study file may name another as its `base:`; the chain of files it
// inherits from, read and parsed, each with its own source so messages name the right file.
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"

namespace needlesteer::study {

/// One file of a study's chain.
struct StudyLayer {
  std::filesystem::path path;  // as opened: the study as given, a base joined to its child's folder
  std::string base;            // this file's `base:` as written; empty for the root-most file
  std::string text;            // the file, verbatim
  YAML::Node root;             // its tree (a mapping; may be null for an empty base)
  YamlSource source;           // for messages: the file's path with line and column
};

/// `file` and the files it inherits from, the root-most base first and `file` last. A base
/// path is relative to the folder of the file that names it. Throws InputError at the `base:`
/// value for a missing or unreadable base, a cycle (naming the chain) or a value that is not a
/// file name, and for an empty file.
std::vector<StudyLayer> read_study_chain(const std::filesystem::path& file);

}  // namespace needlesteer::study
