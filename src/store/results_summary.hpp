#pragma once
#include "core/layers.hpp"
// Per-variant statistics of a results database: what `needlesteer results` and the runner's
// closing table show. Errors are over trials with status `done`; std is the population standard
// deviation (as the variant_summary view).
#include <array>
#include <string>
#include <vector>

#include "core/trial.hpp"
#include "store/sqlite.hpp"

namespace needlesteer::store {

struct VariantStats {
  int idx = 0;
  std::string name, controller;
  std::array<int, 6> by_status{};  // trial counts indexed by TrialStatus
  int total = 0;
  int n_done = 0;
  // End-of-insertion tip error over done trials (m).
  double end_error_mean = kNaN, end_error_std = kNaN, end_error_median = kNaN, end_error_max = kNaN;
  double end_theta1_mean = kNaN, end_theta2_mean = kNaN;  // rad
  // Mean over done trials of the end-of-insertion phase timings (ms).
  double end_mm_ms = kNaN, end_inv_ms = kNaN, end_fe_ms = kNaN, mean_step_ms = kNaN;

  // Expert relabelling (dataset.label_with), over the samples of all trials: how many, how many
  // relabelled, and among those the share where the executed Delta X is more than 10% away
  // from the expert's label, |exec - label| > 0.1 |label| (6-vector norm in m and rad), and the
  // mean of |exec - label| / |label|.
  long long samples = 0, relabelled = 0;
  double off_label_share = kNaN, mean_relative_difference = kNaN;

  // controller.guard, over the trials that recorded it (trial.handed_over_steps not NULL): the
  // control steps the fallback commanded, of all their steps; guarded_trials 0: no guard.
  int guarded_trials = 0;
  long long handed_over_steps = 0, guarded_steps = 0;
  double handed_over_share() const {
    return guarded_steps > 0 ? static_cast<double>(handed_over_steps) / static_cast<double>(guarded_steps) : kNaN;
  }

  int count(TrialStatus s) const { return by_status[static_cast<size_t>(s)]; }
};

/// One entry per variant, in study order.
std::vector<VariantStats> variant_stats(Database& db);

}  // namespace needlesteer::store
