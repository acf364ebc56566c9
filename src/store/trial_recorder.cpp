#include "store/trial_recorder.hpp"
#include "core/layers.hpp"

#include <bit>
#include <cstring>

namespace needlesteer::store {

struct TrialRecorder::Statements {
  explicit Statements(Database& db)
      : running(db,
                "INSERT INTO trial (variant_id, trial_index, seed, status) VALUES (?1, ?2, ?3, 'running')"
                " ON CONFLICT (variant_id, trial_index) DO UPDATE SET status = 'running', reason = NULL"),
        claim_read(db, "SELECT status, owner, heartbeat FROM trial WHERE variant_id = ?1 AND trial_index = ?2"),
        claim_write(db,
                    "INSERT INTO trial (variant_id, trial_index, seed, status, owner, heartbeat)"
                    " VALUES (?1, ?2, ?3, 'running', ?4, ?5) ON CONFLICT (variant_id, trial_index) DO UPDATE SET"
                    " status = 'running', reason = NULL, owner = excluded.owner, heartbeat = excluded.heartbeat"),
        beat(db, "UPDATE trial SET heartbeat = ?1 WHERE owner = ?2 AND status = 'running'"),
        trial(db,
              "INSERT INTO trial (variant_id, trial_index, seed, status, reason, target_x, target_y, target_z,"
              " n_steps, end_tip_error, end_theta1, end_theta2, end_rcm_error, mean_tip_error, max_tip_error,"
              " mean_theta1, mean_theta2, mean_rcm_error, end_depth, end_mm_ms, end_inv_ms, end_fe_ms,"
              " mean_step_ms, wall_s, finished_at, handed_over_steps) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9,"
              " ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?27)"
              " ON CONFLICT (variant_id, trial_index) DO UPDATE SET seed = excluded.seed, status = excluded.status,"
              " reason = excluded.reason, target_x = excluded.target_x, target_y = excluded.target_y,"
              " target_z = excluded.target_z, n_steps = excluded.n_steps, end_tip_error = excluded.end_tip_error,"
              " end_theta1 = excluded.end_theta1, end_theta2 = excluded.end_theta2,"
              " end_rcm_error = excluded.end_rcm_error, mean_tip_error = excluded.mean_tip_error,"
              " max_tip_error = excluded.max_tip_error, mean_theta1 = excluded.mean_theta1,"
              " mean_theta2 = excluded.mean_theta2, mean_rcm_error = excluded.mean_rcm_error,"
              " end_depth = excluded.end_depth, end_mm_ms = excluded.end_mm_ms, end_inv_ms = excluded.end_inv_ms,"
              " end_fe_ms = excluded.end_fe_ms, mean_step_ms = excluded.mean_step_ms, wall_s = excluded.wall_s,"
              " finished_at = excluded.finished_at, handed_over_steps = excluded.handed_over_steps, owner = NULL,"
              " heartbeat = NULL"
              " WHERE trial.status NOT IN ('done', 'failed', 'diverged') AND"
              " (excluded.status IN ('done', 'failed', 'diverged') OR trial.owner IS NULL OR trial.owner = ?26)"
              " RETURNING id"),
        clear_steps(db, "DELETE FROM step WHERE trial_id = ?1"),
        clear_shapes(db, "DELETE FROM shape WHERE trial_id = ?1"),
        step(db,
             "INSERT INTO step VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16,"
             " ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33, ?34, ?35,"
             " ?36, ?37, ?38, ?39, ?40, ?41, ?42, ?43, ?44, ?45, ?46, ?47, ?48, ?49)"),
        shape(db, "INSERT INTO shape (trial_id, step, t, n_nodes, nodes) VALUES (?1, ?2, ?3, ?4, ?5)"),
        clear_samples(db, "DELETE FROM sample WHERE trial_id = ?1"),
        clear_parameters(db, "DELETE FROM trial_parameter WHERE trial_id = ?1"),
        parameter(db, "INSERT INTO trial_parameter (trial_id, key, value) VALUES (?1, ?2, ?3)"),
        sample(db,
               "INSERT INTO sample VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16,"
               " ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33, ?34, ?35,"
               " ?36, ?37, ?38, ?39, ?40)") {}
  Statement running, claim_read, claim_write, beat, trial, clear_steps, clear_shapes, step, shape, clear_samples,
      clear_parameters, parameter, sample;
};

TrialRecorder::TrialRecorder(Database& db, std::string owner, ClaimTiming timing)
    : db_(db), owner_(std::move(owner)), timing_(timing), st_(std::make_unique<Statements>(db)) {}
TrialRecorder::~TrialRecorder() = default;

void TrialRecorder::mark_running(const TrialKey& key, std::uint64_t seed) {
  st_->running.bind(1, key.variant_id).bind(2, key.trial_index).bind(3, seed_to_db(seed));
  st_->running.run();
}

bool TrialRecorder::claim(const TrialKey& key, std::uint64_t seed) {
  Transaction tx(db_);  // BEGIN IMMEDIATE: no other process writes between the look and the claim
  Statement& rd = st_->claim_read;
  rd.bind(1, key.variant_id).bind(2, key.trial_index);
  if (rd.step()) {
    const auto status = trial_status_from_string(rd.column_text(0));
    const std::optional<std::string> owner = rd.column_optional_text(1);
    const double heartbeat = rd.column_double(2);
    rd.reset();
    if (!status || status == TrialStatus::kDone || status == TrialStatus::kFailed || status == TrialStatus::kDiverged)
      return false;
    if (status == TrialStatus::kRunning && owner != owner_ && claim_is_live(owner, heartbeat, unix_now(), timing_))
      return false;
  } else {
    rd.reset();
  }
  Statement& w = st_->claim_write;
  w.bind(1, key.variant_id).bind(2, key.trial_index).bind(3, seed_to_db(seed));
  if (owner_.empty()) w.bind_null(4).bind_null(5);
  else w.bind(4, owner_).bind(5, unix_now());
  w.run();
  tx.commit();
  return true;
}

void TrialRecorder::heartbeat() {
  if (owner_.empty()) return;
  st_->beat.bind(1, unix_now()).bind(2, owner_);
  st_->beat.run();
}

bool TrialRecorder::record(const TrialKey& key, std::uint64_t seed, const TrialResult& r) {
  const TrialSummary s = summarize(r);
  Transaction tx(db_);
  Statement& t = st_->trial;
  t.bind(1, key.variant_id).bind(2, key.trial_index).bind(3, seed_to_db(seed));
  t.bind(4, to_string(r.status));
  if (r.reason.empty()) t.bind_null(5);
  else t.bind(5, r.reason);
  t.bind(6, r.target.x()).bind(7, r.target.y()).bind(8, r.target.z()).bind(9, r.n_steps);
  t.bind(10, s.end_tip_error).bind(11, s.end_theta1).bind(12, s.end_theta2).bind(13, s.end_rcm_error);
  t.bind(14, s.mean_tip_error).bind(15, s.max_tip_error).bind(16, s.mean_theta1).bind(17, s.mean_theta2);
  t.bind(18, s.mean_rcm_error).bind(19, s.end_depth).bind(20, s.end_mm_ms).bind(21, s.end_inv_ms);
  t.bind(22, s.end_fe_ms).bind(23, s.mean_step_ms).bind(24, r.wall_s).bind(25, utc_now_iso8601());
  if (owner_.empty()) t.bind_null(26);
  else t.bind(26, owner_);
  if (r.handed_over_steps < 0) t.bind_null(27);
  else t.bind(27, r.handed_over_steps);
  if (!t.step()) {  // the row holds a result, or another run's claim: leave it
    t.reset();
    return false;
  }
  const std::int64_t trial_id = t.column_int(0);
  t.reset();
  st_->clear_steps.bind(1, trial_id);
  st_->clear_steps.run();
  st_->clear_shapes.bind(1, trial_id);
  st_->clear_shapes.run();
  st_->clear_samples.bind(1, trial_id);
  st_->clear_samples.run();
  st_->clear_parameters.bind(1, trial_id);
  st_->clear_parameters.run();
  for (const DrawnValue& d : r.parameters) {
    st_->parameter.bind(1, trial_id).bind(2, d.key).bind(3, d.value);
    st_->parameter.run();
  }

  Statement& p = st_->step;
  for (const StepSample& x : r.steps) {
    int c = 1;
    const auto put = [&](auto v) { p.bind(c++, v); };
    const auto put_n = [&](const auto& vec, int n) {
      for (int k = 0; k < n; ++k) put(vec[k]);
    };
    put(trial_id);
    put(x.step);
    put(x.t);
    put_n(x.tip, 3);
    put_n(x.target, 3);
    for (double v : {x.tip_error, x.theta1, x.theta2, x.rcm_error, x.depth}) put(v);
    put_n(x.cmd_pose, 6);
    put_n(x.eef_pose, 6);
    put_n(x.delta_x, 6);
    put_n(x.base_force, 3);
    put_n(x.joints, 6);
    for (double v : {x.mm_ms, x.inv_ms, x.fe_ms}) put(v);
    put(x.n_constraints);
    put(x.solver_iterations);
    put(x.solver_residual);
    if (x.handed_over < 0) {
      p.bind_null(c++);
      p.bind_null(c++);
    } else {
      put(x.guard_score);
      put(x.handed_over);
    }
    p.run();
  }
  for (const NeedleShape& sh : r.shapes) {
    const std::string blob = encode_shape_nodes(sh);
    st_->shape.bind(1, trial_id).bind(2, sh.step).bind(3, sh.t).bind(4, static_cast<int>(sh.nodes.size()));
    st_->shape.bind_blob(5, blob.data(), static_cast<int>(blob.size()));
    st_->shape.run();
  }
  Statement& q = st_->sample;
  for (const LearningSample& x : r.samples) {
    q.bind(1, trial_id).bind(2, x.step);
    for (int k = 0; k < 14; ++k) q.bind(3 + k, x.input[k]);
    for (int k = 0; k < 6; ++k) q.bind(17 + k, x.output[k]);
    for (int k = 0; k < 6; ++k) x.relabelled ? q.bind(23 + k, x.executed[k]) : q.bind_null(23 + k);
    for (int k = 0; k < 3; ++k) {
      q.bind(29 + k, x.tip_direction[k]);
      q.bind(32 + k, x.aim_direction[k]);
      q.bind(35 + k, x.entry_point[k]);
      q.bind(38 + k, x.target_step[k]);
    }
    q.run();
  }
  tx.commit();
  return true;
}

std::string encode_shape_nodes(const NeedleShape& shape) {
  std::string out;
  out.reserve(shape.nodes.size() * 24);
  for (const Vec3& n : shape.nodes)
    for (int k = 0; k < 3; ++k) {
      const auto bits = std::bit_cast<std::uint64_t>(n[k]);
      for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xff));
    }
  return out;
}

}  // namespace needlesteer::store
