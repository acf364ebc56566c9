#pragma once
#include "core/layers.hpp"
// A loaded, resolved study: the unit of reproducibility (docs/design.md).
// Contract between the YAML loader (study/study_loader.*) and the runner/store/CLI.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "control/trial_config.hpp"

namespace needlesteer::study {

/// One compared configuration, run on the same trials (same targets and seeds) as the others.
struct VariantSpec {
  std::string name;            // unique in the study (default: the controller kind)
  std::string controller;      // config.controller.kind
  std::string overrides_yaml;  // this variant's overrides of the base study, as YAML
  std::string resolved_yaml;   // the variant's full TrialConfig as YAML (every default filled in)
  TrialConfig config;
};

struct Study {
  std::string name;  // study.name (default: the file's stem)
  std::string description;
  std::string source_path;         // as given
  std::string yaml_text;           // the file, verbatim (its bases are in resolved_yaml, not here)
  std::vector<std::string> bases;  // `base:` as each file of the chain writes it, the file's own first
  std::string resolved_yaml;       // the whole resolved study (study settings + base + variants), with --set applied
  std::string content_hash;        // stable hash of resolved_yaml: equal for equal studies
  std::uint64_t seed = 1;
  int trials = 1;                      // trials per variant
  std::vector<std::string> overrides;  // the --set items applied, in order (their effect is in resolved_yaml)
  std::vector<VariantSpec> variants;

  /// "# base: a.yaml -> b.yaml\n" (the file's base, then that file's base, ...), or "" without
  /// `base:`. Not part of resolved_yaml: the study a chain resolves to is the same study, with
  /// the same content hash, as the one file it replaces.
  std::string inheritance_comment() const;
};

/// Overrides from the command line: "--set key.path=value" items and "--trials N".
struct StudyOverrides {
  std::vector<std::string> set;  // "tissue.material.young_modulus=8 kPa", ...
  std::optional<int> trials;
};

/// Reads, validates and resolves a study file. Throws InputError (file:line:column, key,
/// expected) on bad input.
Study load_study(const std::filesystem::path& file, const StudyOverrides& overrides = {});

/// The same from a study's text (one compiled into the program: study/convergence_study.hpp).
/// `name` stands for the file's path: messages name it (name:line:column), its stem is the
/// default study.name, its folder resolves model paths. A text study cannot inherit: `base:` is
/// an InputError at its line. Equal text and overrides give the study, and the content hash,
/// that load_study gives for a file holding that text.
Study load_study_text(const std::string& text, const std::string& name, const StudyOverrides& overrides = {});

/// The seed of trial `trial_index`: depends only on the study seed and the index, so every
/// variant runs the same trial with the same seed (identical targets).
std::uint64_t trial_seed(std::uint64_t study_seed, int trial_index);

}  // namespace needlesteer::study
