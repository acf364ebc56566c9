#pragma once
#include "core/layers.hpp"
// The runs behind one figure set: several databases (one per study) combined, their finished
// trials grouped by (scenario, controller). Variants of different studies with the same
// controller name are the same series.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "report/run_database.hpp"
#include "report/scenario.hpp"

namespace needlesteer::report {

/// Swept studies (report/fig_sweeps.hpp, report/fig_generalization.hpp), drawn on their own and
/// left out of the pooled groups. kGeneralization: every variant is named <cell>+<controller>
/// (studies/generalization_gel.yaml); else kMismatch: a model-based variant's
/// controller.internal_model differs from the world;
/// else kSteerability: fixed-curvature arc variants at two or more curvatures or stiffnesses;
/// else kMismatch when a learned controller runs on a world other than the study's base.
/// Dataset variants do not count.
enum class SweepKind { kNone, kMismatch, kSteerability, kGeneralization };
/// A generalization study's variant name, <cell>+<controller> (split at the last '+'): false for another name.
bool split_generalization_name(const std::string& name, std::string& cell, std::string& controller);
SweepKind sweep_kind(const RunDatabase& db);
/// The controller's model over the world, (Young's modulus, friction coefficient): a model-based
/// controller's internal_model scales; a learned one's model is the study's base world.
std::pair<double, double> mismatch_ratios(const RunDatabase& db, const VariantRow& v);
/// The variant's world against the study's base world: base / world for (Young's modulus,
/// friction coefficient), the ratio a learned controller trained on the base meets there.
std::pair<double, double> world_ratios(const RunDatabase& db, const VariantRow& v);
/// A model-based variant whose model is its world (no internal_model scale) in a world other
/// than the base: the mismatch figure's reference for that world.
bool matched_reference(const RunDatabase& db, const VariantRow& v);
/// The series name of matched references: "<kind> (model = world)".
std::string matched_series(const std::string& controller);
/// The series name of a guarded learned controller (controller.guard.enabled): "<kind>-guarded",
/// a series of its own beside the unguarded one.
std::string guarded_series(const std::string& controller);
/// A swept study's series of the variant: a mismatch figure's matched reference, a guarded
/// learned controller, or the controller's kind.
std::string sweep_series(const RunDatabase& db, const VariantRow& v, SweepKind kind);
/// An arc of one curvature (trajectory.min_curvature = max_curvature > 0).
bool fixed_arc(const ScenarioInfo& s);
/// Equal within 1e-9 relative.
bool nearly_equal(double a, double b);

/// A finished trial and the database that holds it.
struct TrialRef {
  const RunDatabase* db = nullptr;
  const TrialRow* trial = nullptr;
};

struct SeriesGroup {
  ScenarioKind scenario = ScenarioKind::kStaticStraight;
  std::string controller;
  std::vector<TrialRef> trials;  // done trials, in database then variant then trial order
};

class FigureInputs {
 public:
  /// Opens every database. A database that cannot be read, is empty, or has no finished trial is
  /// reported in `messages` and left out; the others are still used.
  FigureInputs(const std::vector<std::filesystem::path>& files, std::vector<std::string>& messages);

  const std::vector<SeriesGroup>& groups() const { return groups_; }
  /// Groups of one scenario family: the gel cases (liver = false) or the liver.
  std::vector<const SeriesGroup*> select(bool liver) const;
  /// Controllers in display order (learned first, then iso, obj, open-loop, others by name).
  const std::vector<std::string>& controllers() const { return controllers_; }
  /// The colour index of a controller: stable across all figures of the set.
  int controller_index(const std::string& controller) const;
  /// Names of the studies whose trials are in `groups` ("a, b, c").
  std::string study_names(const std::vector<const SeriesGroup*>& groups) const;
  const std::vector<std::unique_ptr<RunDatabase>>& databases() const { return dbs_; }

 private:
  std::vector<std::unique_ptr<RunDatabase>> dbs_;
  std::vector<SeriesGroup> groups_;
  std::vector<std::string> controllers_;
};

/// The paper's name of a controller kind ("fcn" -> "FCN (MLP)", "iso-constraint" -> "Iso-constraint").
std::string controller_label(const std::string& controller);
/// Total number of trials in `groups`.
int trial_count(const std::vector<const SeriesGroup*>& groups);
/// The trials of `groups` counted per controller, for a figure's title: "4 finished trials x 3
/// controllers" when every controller has as many, else "10 finished trials: fcn 4, iso-constraint 6"
/// (controllers in their first appearance's order), so a reader sees how many runs each curve pools.
std::string trial_count_label(const std::vector<const SeriesGroup*>& groups);

}  // namespace needlesteer::report
