#pragma once
#include "core/layers.hpp"
// The `training_run` and `training_epoch` rows (schema/results.sql) of one run: the run is
// inserted as 'running' before the first epoch, each epoch is committed as it ends, and the
// run row is completed at the end (so a crash leaves a 'running' row with its epochs).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "store/results_db.hpp"

namespace needlesteer::learn {

struct RunStart {
  std::string name, scenario, source_path, yaml, resolved_yaml, architecture, datasets_json;
  std::string program_version, git_revision, host;
  int threads = 0;
  std::uint64_t seed = 0;
  std::int64_t n_train = 0, n_validation = 0, n_test = 0;        // samples
  int trials_train = 0, trials_validation = 0, trials_test = 0;  // insertions
  std::optional<double> initial_loss;
  std::string status = "running";
};

struct RunEnd {
  std::optional<double> final_loss;
  std::optional<int> best_epoch;  // 1-based
  int epochs_run = 0;
  std::string test_rmse_json, model_path, model_hash;
  std::string status;  // done | interrupted | imported
  double wall_s = 0.0;
};

struct EpochRow {
  int epoch = 0;  // 1-based
  double train_loss = 0.0, validation_loss = 0.0, learning_rate = 0.0, samples_per_s = 0.0, wall_s = 0.0;
};

class TrainingRecorder {
 public:
  /// Opens the output database: it must exist and be a needlesteer results database of this
  /// schema (InputError otherwise).
  explicit TrainingRecorder(const std::filesystem::path& db);
  /// Inserts the run row; returns its id.
  std::int64_t begin(const RunStart& run);
  void epoch(const EpochRow& row);
  void finish(const RunEnd& end);
  std::int64_t run_id() const { return run_id_; }
  const std::filesystem::path& path() const { return results_.path(); }

 private:
  ResultsDb results_;
  std::int64_t run_id_ = 0;
};

}  // namespace needlesteer::learn
