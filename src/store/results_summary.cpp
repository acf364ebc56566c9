#include "store/results_summary.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace needlesteer::store {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double mean_finite(const std::vector<double>& v) {
  double sum = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) sum += x, ++n;
  return n ? sum / n : kNaN;
}

}  // namespace

std::vector<VariantStats> variant_stats(Database& db) {
  std::vector<VariantStats> out;
  std::vector<std::int64_t> ids;
  {
    Statement st(db, "SELECT id, idx, name, controller FROM variant ORDER BY idx");
    while (st.step()) {
      ids.push_back(st.column_int(0));
      VariantStats v;
      v.idx = static_cast<int>(st.column_int(1));
      v.name = st.column_text(2);
      v.controller = st.column_text(3);
      out.push_back(std::move(v));
    }
  }
  Statement trials(db,
                   "SELECT status, end_tip_error, end_theta1, end_theta2, end_mm_ms, end_inv_ms, end_fe_ms,"
                   " mean_step_ms, handed_over_steps, n_steps FROM trial WHERE variant_id = ?1");
  for (size_t i = 0; i < out.size(); ++i) {
    VariantStats& v = out[i];
    std::vector<double> err, th1, th2, mm, inv, fe, step;
    trials.bind(1, ids[i]);
    while (trials.step()) {
      const auto status = trial_status_from_string(trials.column_text(0));
      NS_CHECK(status.has_value(), "unknown trial status in the database");
      ++v.by_status[static_cast<size_t>(*status)];
      ++v.total;
      if (!trials.is_null(8) && !trials.is_null(9)) {
        ++v.guarded_trials;
        v.handed_over_steps += trials.column_int(8);
        v.guarded_steps += trials.column_int(9);
      }
      if (*status != TrialStatus::kDone) continue;
      ++v.n_done;
      if (!trials.is_null(1)) err.push_back(trials.column_double(1));
      th1.push_back(trials.column_double(2));
      th2.push_back(trials.column_double(3));
      mm.push_back(trials.column_double(4));
      inv.push_back(trials.column_double(5));
      fe.push_back(trials.column_double(6));
      step.push_back(trials.column_double(7));
    }
    trials.reset();
    if (!err.empty()) {
      v.end_error_mean = mean_finite(err);
      double ss = 0;
      for (double e : err) ss += (e - v.end_error_mean) * (e - v.end_error_mean);
      v.end_error_std = std::sqrt(ss / static_cast<double>(err.size()));
      v.end_error_median = median(err);
      v.end_error_max = *std::max_element(err.begin(), err.end());
    }
    v.end_theta1_mean = mean_finite(th1);
    v.end_theta2_mean = mean_finite(th2);
    v.end_mm_ms = mean_finite(mm);
    v.end_inv_ms = mean_finite(inv);
    v.end_fe_ms = mean_finite(fe);
    v.mean_step_ms = mean_finite(step);
  }
  Statement labels(
      db,
      "WITH d AS (SELECT s.exec_dx IS NOT NULL AS re,"
      " (s.exec_dx-s.dx)*(s.exec_dx-s.dx) + (s.exec_dy-s.dy)*(s.exec_dy-s.dy) + (s.exec_dz-s.dz)*(s.exec_dz-s.dz)"
      " + (s.exec_drx-s.drx)*(s.exec_drx-s.drx) + (s.exec_dry-s.dry)*(s.exec_dry-s.dry)"
      " + (s.exec_drz-s.drz)*(s.exec_drz-s.drz) AS diff2,"
      " s.dx*s.dx + s.dy*s.dy + s.dz*s.dz + s.drx*s.drx + s.dry*s.dry + s.drz*s.drz AS label2"
      " FROM sample s JOIN trial t ON s.trial_id = t.id WHERE t.variant_id = ?1)"
      " SELECT COUNT(*), TOTAL(re), TOTAL(re AND diff2 > 0.01 * label2),"
      " AVG(CASE WHEN re AND label2 > 0 THEN sqrt(diff2 / label2) END) FROM d");
  for (size_t i = 0; i < out.size(); ++i) {
    VariantStats& v = out[i];
    labels.bind(1, ids[i]);
    if (labels.step()) {
      v.samples = labels.column_int(0);
      v.relabelled = static_cast<long long>(labels.column_double(1));
      if (v.relabelled > 0) {
        v.off_label_share = labels.column_double(2) / static_cast<double>(v.relabelled);
        if (!labels.is_null(3)) v.mean_relative_difference = labels.column_double(3);
      }
    }
    labels.reset();
  }
  return out;
}

}  // namespace needlesteer::store
