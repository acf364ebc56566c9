#pragma once
#include "core/layers.hpp"
// The layout of a study file: a `study:` section, the base TrialConfig sections at top level,
// and `variants:` (a list of TrialConfig overrides, read separately by the loader).
#include <string>

#include "control/trial_config.hpp"
#include "core/config.hpp"

namespace needlesteer::study {

/// Study-level settings (the `study:` section).
struct StudySettings {
  std::string name;  // empty: the file name without its extension
  std::string description;
  unsigned long long seed = 1;
  int trials = 200;  // per variant

  void visit_fields(ConfigVisitor& v) {
    v.text("name", name, {"study name (results/<name>.sqlite); empty: the file name without .yaml"});
    v.text("description", description, {"free text stored with the results"});
    v.seed("seed", seed,
           {"study seed: trial i of every variant uses trial_seed(seed, i), so all variants see the same targets"});
    v.integer("trials", trials, Bounds::at_least(1),
              {"trials per variant (--trials overrides it)", "paper IV.B: 200 insertions per scenario"});
  }
};

/// Visits a study file's top level, except `variants`.
inline void visit_study_document(ConfigVisitor& v, StudySettings& settings, TrialConfig& base) {
  visit_section(v, "study", settings, {"study-level settings"});
  base.visit_fields(v);
}

inline constexpr Doc kVariantNameDoc{
    "variant name, unique in the study (letters, digits, '_', '-', '+'); default: controller.kind"};

/// Visits one entry of `variants:`: its name and the TrialConfig it overrides.
inline void visit_variant(ConfigVisitor& v, std::string& name, TrialConfig& config) {
  v.text("name", name, kVariantNameDoc);
  config.visit_fields(v);
}

}  // namespace needlesteer::study
