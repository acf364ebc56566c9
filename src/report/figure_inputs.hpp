#pragma once
// The runs behind one figure set: several databases (one per study) combined, their finished
// trials grouped by (scenario, controller). Variants of different studies with the same
// controller name are the same series.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "report/run_database.hpp"
#include "report/scenario.hpp"

namespace needlesteer::report {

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

}  // namespace needlesteer::report
