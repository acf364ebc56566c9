#include "report/run_database.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "store/results_db.hpp"

namespace needlesteer::report {

static_assert(kResultsSchemaVersion == needlesteer::store::kResultsSchemaVersion &&
                  kResultsApplicationId == needlesteer::store::kResultsApplicationId,
              "the figures read the results schema the store writes");

int VariantRow::done_count() const {
  int n = 0;
  for (const auto& t : trials) n += t.status == "done";
  return n;
}

RunDatabase::RunDatabase(const std::filesystem::path& file) : db_(std::make_unique<SqliteReader>(file)) {
  const long long app = db_->scalar_int("PRAGMA application_id");
  const long long version = db_->scalar_int("PRAGMA user_version");
  schema_version_ = version;
  const bool has_study = db_->has_table("study");
  if (app == 0 && !has_study && db_->scalar_int("SELECT count(*) FROM sqlite_master") == 0)
    return;  // a zero-byte or fresh SQLite file: empty
  if (app != kResultsApplicationId)
    throw InputError(file.string(), "not a needlesteer results database (application_id " + std::to_string(app) + ")");
  if (version > kResultsSchemaVersion)
    throw InputError(file.string(), "results schema version " + std::to_string(version) +
                                        " is newer than this program reads (" + std::to_string(kResultsSchemaVersion) +
                                        ")");
  if (!has_study) return;
  {
    auto st = db_->prepare("SELECT name, source_path, resolved_yaml FROM study ORDER BY id LIMIT 1");
    if (st.step()) {
      study_name_ = st.text_at(0);
      study_source_path_ = st.text_at(1);
      base_ = classify_scenario(st.text_at(2), study_name_);  // the base settings head the resolved study
    }
  }
  auto vs = db_->prepare("SELECT id, idx, name, controller, resolved_yaml FROM variant ORDER BY idx");
  while (vs.step()) {
    VariantRow v;
    v.id = vs.int_at(0);
    v.idx = static_cast<int>(vs.int_at(1));
    v.name = vs.text_at(2);
    v.controller = vs.text_at(3);
    v.scenario = classify_scenario(vs.text_at(4), study_name_);
    variants_.push_back(std::move(v));
  }
  // Schema 7 added trial.handed_over_steps (controller.guard); older files have none (-1).
  const bool guard_column = version >= 7;
  auto ts = db_->prepare(std::string("SELECT id, trial_index, status, target_x, target_y, target_z, end_tip_error, "
                                     "end_theta1, end_mm_ms, end_inv_ms, end_fe_ms, n_steps, ") +
                         (guard_column ? "handed_over_steps" : "NULL") +
                         " FROM trial WHERE variant_id = ?1 ORDER BY trial_index");
  for (auto& v : variants_) {
    ts.reset();
    ts.bind(1, v.id);
    while (ts.step()) {
      TrialRow t;
      t.id = ts.int_at(0);
      t.trial_index = static_cast<int>(ts.int_at(1));
      t.status = ts.text_at(2);
      t.target = Vec3(ts.real_at(3), ts.real_at(4), ts.real_at(5));
      t.end_tip_error = ts.real_at(6);
      t.end_theta1 = ts.real_at(7);
      t.end_mm_ms = ts.real_at(8);
      t.end_inv_ms = ts.real_at(9);
      t.end_fe_ms = ts.real_at(10);
      t.n_steps = ts.is_null(11) ? 0 : static_cast<int>(ts.int_at(11));
      t.handed_over_steps = ts.is_null(12) ? -1 : ts.int_at(12);
      v.trials.push_back(std::move(t));
    }
  }
}

int RunDatabase::done_count() const {
  int n = 0;
  for (const auto& v : variants_) n += v.done_count();
  return n;
}

std::vector<StepRow> RunDatabase::steps(long long trial_id) const {
  std::vector<StepRow> out;
  auto st =
      db_->prepare(std::string("SELECT step, t, tip_error, theta1, tip_x, tip_y, tip_z, target_x, target_y, "
                               "target_z, ") +
                   (schema_version_ >= 7 ? "handed_over" : "NULL") + " FROM step WHERE trial_id = ?1 ORDER BY step");
  st.bind(1, trial_id);
  while (st.step()) {
    StepRow r;
    r.step = static_cast<int>(st.int_at(0));
    r.t = st.real_at(1);
    r.tip_error = st.real_at(2);
    r.theta1 = st.real_at(3);
    r.tip = Vec3(st.real_at(4), st.real_at(5), st.real_at(6));
    r.target = Vec3(st.real_at(7), st.real_at(8), st.real_at(9));
    r.handed_over = st.is_null(10) ? -1 : static_cast<int>(st.int_at(10));
    out.push_back(r);
  }
  return out;
}

std::array<double, 3> RunDatabase::end_phase_ms(long long trial_id) const {
  std::array<std::vector<double>, 3> v;
  auto st = db_->prepare("SELECT mm_ms, inv_ms, fe_ms FROM step WHERE trial_id = ?1 ORDER BY step");
  st.bind(1, trial_id);
  while (st.step())
    for (int k = 0; k < 3; ++k) v[static_cast<size_t>(k)].push_back(st.real_at(k));
  std::array<double, 3> out{};
  for (size_t k = 0; k < 3; ++k) {
    const size_t n = v[k].size(), tail = std::max<size_t>(1, n / 10);
    std::vector<double> last;
    for (size_t i = n - std::min(n, tail); i < n; ++i)
      if (std::isfinite(v[k][i])) last.push_back(v[k][i]);
    if (last.empty()) {
      out[k] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::sort(last.begin(), last.end());
    const size_t m = last.size();
    out[k] = m % 2 ? last[m / 2] : 0.5 * (last[m / 2 - 1] + last[m / 2]);
  }
  return out;
}

std::vector<ShapeRow> RunDatabase::shapes(long long trial_id) const {
  std::vector<ShapeRow> out;
  auto st = db_->prepare("SELECT step, t, n_nodes, nodes FROM shape WHERE trial_id = ?1 ORDER BY step");
  st.bind(1, trial_id);
  while (st.step()) {
    ShapeRow r;
    r.step = static_cast<int>(st.int_at(0));
    r.t = st.real_at(1);
    const auto n = static_cast<size_t>(st.int_at(2));
    const auto blob = st.blob_at(3);
    if (blob.size() != n * 3 * sizeof(double))
      throw InputError(path().string(), "shape of trial " + std::to_string(trial_id) + " step " +
                                            std::to_string(r.step) + ": blob size does not match n_nodes");
    r.nodes.resize(n);
    // Little-endian float64 (schema); this code targets little-endian hosts (x86-64, arm64).
    for (size_t i = 0; i < n; ++i) {
      double xyz[3];
      std::memcpy(xyz, blob.data() + i * 3 * sizeof(double), sizeof xyz);
      r.nodes[i] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace needlesteer::report
