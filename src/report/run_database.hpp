#pragma once
#include "core/layers.hpp"
// One results database as the figures see it: the study, its variants (with their scenario) and
// the trial rows; step series and needle shapes are read on demand. Read-only, never re-simulates.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "report/scenario.hpp"
#include "report/sqlite_reader.hpp"

namespace needlesteer::report {

struct TrialRow {
  long long id = 0;
  int trial_index = 0;
  std::string status;          // pending | running | done | failed | diverged | interrupted
  Vec3 target = Vec3::Zero();  // final target at t = 0 (m)
  double end_tip_error = 0.0;  // m (NaN when NULL)
  double end_theta1 = 0.0;     // rad
  double end_mm_ms = 0.0, end_inv_ms = 0.0, end_fe_ms = 0.0;  // ms (NaN when NULL)
  int n_steps = 0;                                            // control steps simulated (0 when NULL)
  long long handed_over_steps = -1;                           // controller.guard's fallback steps; -1: no guard
};

struct VariantRow {
  long long id = 0;
  int idx = 0;
  std::string name;
  std::string controller;
  ScenarioInfo scenario;
  std::vector<TrialRow> trials;  // ordered by trial_index
  int done_count() const;
};

/// One stored step, the columns the figures use (SI).
struct StepRow {
  int step = 0;
  double t = 0.0;              // s
  double tip_error = 0.0;      // m
  double theta1 = 0.0;         // rad
  Vec3 tip = Vec3::Zero();     // m
  Vec3 target = Vec3::Zero();  // m
  int handed_over = -1;        // controller.guard: 1 the fallback commanded the step, 0 the network; -1 no guard
};

struct ShapeRow {
  int step = 0;
  double t = 0.0;           // s
  std::vector<Vec3> nodes;  // base first (m)
};

class RunDatabase {
 public:
  /// Opens and checks the file (application_id, schema version); reads study, variants, trials.
  /// Throws InputError for a missing, foreign or newer file. An empty database (no study row)
  /// loads with empty() true.
  explicit RunDatabase(const std::filesystem::path& file);

  bool empty() const { return study_name_.empty() && variants_.empty(); }
  const std::string& study_name() const { return study_name_; }
  /// The study file's path as given when it was run (study.source_path).
  const std::string& study_source_path() const { return study_source_path_; }
  const std::filesystem::path& path() const { return db_->path(); }
  const std::vector<VariantRow>& variants() const { return variants_; }
  /// The study's base settings (before any variant's overrides), classified like a variant.
  const ScenarioInfo& base() const { return base_; }
  int done_count() const;
  const SqliteReader& reader() const { return *db_; }

  /// The stored series of one trial, ordered by step.
  std::vector<StepRow> steps(long long trial_id) const;
  /// Phase timings (ms) MM, Inv, FE at the end of insertion from the step series: medians over
  /// the last 10% of the stored steps (at least one), as trial.end_*_ms is defined. NaN if none.
  std::array<double, 3> end_phase_ms(long long trial_id) const;
  /// The stored needle shapes of one trial, ordered by step.
  std::vector<ShapeRow> shapes(long long trial_id) const;

 private:
  std::unique_ptr<SqliteReader> db_;
  std::string study_name_, study_source_path_;
  long long schema_version_ = 0;
  ScenarioInfo base_;
  std::vector<VariantRow> variants_;
};

/// The schema's application_id ('NSTK') and the newest schema version this code reads (the
/// store's, store/results_db.hpp: run_database.cpp checks they agree).
inline constexpr long long kResultsApplicationId = 1314018379;
inline constexpr long long kResultsSchemaVersion = 7;

}  // namespace needlesteer::report
