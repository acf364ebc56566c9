#include "learn/training_record.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::learn {
namespace {

Statement& bind_optional(Statement& st, int i, const std::optional<double>& v) {
  return v ? st.bind(i, *v) : st.bind_null(i);
}

}  // namespace

TrainingRecorder::TrainingRecorder(const std::filesystem::path& db) : results_(db, ResultsDb::Open::kExisting) {}

std::int64_t TrainingRecorder::begin(const RunStart& r) {
  Statement st(results_.db(),
               "INSERT INTO training_run (name, scenario, source_path, yaml, resolved_yaml, architecture,"
               " datasets_json, program_version, git_revision, host, threads, seed, n_train, n_validation, n_test,"
               " trials_train, trials_validation, trials_test, initial_loss, status, started_at)"
               " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  st.bind(1, r.name).bind(2, r.scenario).bind(3, r.source_path).bind(4, r.yaml).bind(5, r.resolved_yaml);
  st.bind(6, r.architecture).bind(7, r.datasets_json).bind(8, r.program_version).bind(9, r.git_revision);
  st.bind(10, r.host).bind(11, r.threads).bind(12, seed_to_db(r.seed)).bind(13, r.n_train).bind(14, r.n_validation);
  st.bind(15, r.n_test).bind(16, r.trials_train).bind(17, r.trials_validation).bind(18, r.trials_test);
  bind_optional(st, 19, r.initial_loss).bind(20, r.status).bind(21, utc_now_iso8601());
  st.run();
  run_id_ = results_.db().last_insert_rowid();
  return run_id_;
}

void TrainingRecorder::epoch(const EpochRow& e) {
  NS_CHECK(run_id_ > 0, "TrainingRecorder::epoch before begin");
  Statement st(results_.db(),
               "INSERT INTO training_epoch (run_id, epoch, train_loss, validation_loss, learning_rate, samples_per_s,"
               " wall_s) VALUES (?,?,?,?,?,?,?)");
  st.bind(1, run_id_).bind(2, e.epoch).bind(3, e.train_loss).bind(4, e.validation_loss).bind(5, e.learning_rate);
  st.bind(6, e.samples_per_s).bind(7, e.wall_s);
  st.run();
}

void TrainingRecorder::finish(const RunEnd& e) {
  NS_CHECK(run_id_ > 0, "TrainingRecorder::finish before begin");
  Statement st(results_.db(),
               "UPDATE training_run SET final_loss = ?, best_epoch = ?, epochs_run = ?, test_rmse_json = ?,"
               " model_path = ?, model_hash = ?, status = ?, wall_s = ?, finished_at = ? WHERE id = ?");
  bind_optional(st, 1, e.final_loss);
  if (e.best_epoch) st.bind(2, *e.best_epoch);
  else st.bind_null(2);
  st.bind(3, e.epochs_run).bind(4, e.test_rmse_json).bind(5, e.model_path).bind(6, e.model_hash).bind(7, e.status);
  st.bind(8, e.wall_s).bind(9, utc_now_iso8601()).bind(10, run_id_);
  st.run();
}

}  // namespace needlesteer::learn
