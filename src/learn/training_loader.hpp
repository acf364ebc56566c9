#pragma once
#include "core/layers.hpp"
// load_training: training file -> YAML tree -> TrainingConfig (+ --set, --threads) -> checks ->
// resolved YAML. The same reader as studies (io/yaml_reader.hpp): unknown keys, types, bounds
// and choices are InputErrors "file:line:column: key.path: what; expected ...".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"
#include "learn/training_config.hpp"

namespace needlesteer::learn {

/// Command-line overrides: "--set key.path=value" items (applied in order) and --threads.
struct TrainingOverrides {
  std::vector<std::string> set;
  std::optional<int> threads;
};

/// A loaded, checked, resolved training file.
struct TrainingSpec {
  TrainingConfig config;
  std::string source_path;             // as given
  std::filesystem::path base_dir;      // the training file's folder: relative paths resolve here
  std::string yaml_text;               // the file, verbatim
  std::string resolved_yaml;           // every default filled in, overrides applied
  std::vector<std::string> overrides;  // the --set items applied, in order

  /// `p` relative to the training file (absolute paths stay as they are).
  std::filesystem::path resolve(const std::string& p) const;
  std::vector<std::filesystem::path> database_paths() const;
  /// output.database, or the first data database.
  std::filesystem::path output_database() const;
  /// output.model, or <first database's folder>/<name>.nsmodel.
  std::filesystem::path model_path() const;
};

/// Reads, checks and resolves a training file. Throws InputError on bad input.
TrainingSpec load_training(const std::filesystem::path& file, const TrainingOverrides& overrides = {});

/// Applies one YAML mapping (the file, or a --set tree) onto `config`: keys present overwrite,
/// missing keys keep their values.
void apply_training_yaml(const YAML::Node& root, const YamlSource& source, TrainingConfig& config);

/// The whole config as block YAML, lists in flow style; reads back to the same config.
std::string write_training_yaml(TrainingConfig& config);

}  // namespace needlesteer::learn
