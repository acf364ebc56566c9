// End to end in-process: the loss falls, the run and its epochs are stored, the model file
// round-trips, the same seed and threads give the same weights bit for bit, a stop request
// keeps the best model so far.
#include "learn/training_run.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "learn_test_util.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {
namespace {

using testing::make_dataset_db;
using testing::ScratchDir;
using testing::small_training_yaml;
using testing::SyntheticStudy;
using testing::write_file;

// 40 insertions x 50 samples = 2000 samples.
SyntheticStudy two_thousand() {
  SyntheticStudy s;
  s.trials = 40;
  s.samples_per_trial = 50;
  return s;
}

// 12 insertions x 40 samples in dir/data.sqlite, and the small training file reading it.
std::filesystem::path small_dataset_and_training_file(const ScratchDir& dir) {
  SyntheticStudy s;
  s.trials = 12;
  s.samples_per_trial = 40;
  make_dataset_db(dir / "data.sqlite", s);
  return write_file(dir / "small.yaml", small_training_yaml());
}

RunOutcome train(const std::filesystem::path& file, const std::vector<std::string>& set = {},
                 const StopFlag* stop = nullptr) {
  TrainingOverrides o;
  o.set = set;
  RunOptions options;
  options.command_line = "needlesteer train " + file.string();
  options.stop = stop;
  return run_training(load_training(file, o), options);
}

TEST(TrainingRun, LossFallsAndTheRunEpochsAndModelAreStored) {
  ScratchDir dir("learn");
  make_dataset_db(dir / "data.sqlite", two_thousand());
  const auto file = write_file(dir / "small.yaml", small_training_yaml());
  const RunOutcome o = train(file, {"optimizer.epochs=30", "network.hidden=[32, 32]"});

  EXPECT_EQ(o.status, "done");
  EXPECT_EQ(o.epochs_run, 30);
  EXPECT_GT(o.initial_loss, 0.5);
  EXPECT_LT(o.final_loss, 0.5 * o.initial_loss) << "initial " << o.initial_loss << " final " << o.final_loss;
  EXPECT_EQ(o.insertions[0] + o.insertions[1] + o.insertions[2], 40);
  EXPECT_EQ(o.insertions[1], 6);
  EXPECT_EQ(o.samples[0] + o.samples[1] + o.samples[2], 2000);
  EXPECT_EQ(o.samples[1], 6 * 50);  // whole insertions
  ASSERT_EQ(o.test_rmse.size(), 6);
  EXPECT_LT(o.test_rmse[0], 2e-3);  // m: dx is ~1e-3 scale
  EXPECT_EQ(o.model_path, (dir / "small.nsmodel").lexically_normal());

  Database db(dir / "data.sqlite", Database::Mode::kReadWrite);
  Statement run(db,
                "SELECT name, scenario, architecture, status, n_train, n_validation, n_test, trials_train,"
                " trials_validation, trials_test, initial_loss, final_loss, best_epoch, epochs_run, model_path,"
                " model_hash, datasets_json, test_rmse_json, threads, seed, wall_s, finished_at, resolved_yaml,"
                " git_revision, host FROM training_run WHERE id = ?");
  run.bind(1, o.run_id);
  ASSERT_TRUE(run.step());
  EXPECT_EQ(run.column_text(0), "small");
  EXPECT_EQ(run.column_text(1), "Synthetic");
  EXPECT_EQ(run.column_text(2), "fcn");
  EXPECT_EQ(run.column_text(3), "done");
  EXPECT_EQ(run.column_int(4), o.samples[0]);
  EXPECT_EQ(run.column_int(5) + run.column_int(6), o.samples[1] + o.samples[2]);
  EXPECT_EQ(run.column_int(7) + run.column_int(8) + run.column_int(9), 40);
  EXPECT_EQ(run.column_double(10), o.initial_loss);
  EXPECT_EQ(run.column_double(11), o.final_loss);
  const int best = static_cast<int>(run.column_int(12));
  EXPECT_EQ(best, o.best_epoch);
  EXPECT_GE(best, 1);
  EXPECT_LE(best, 30);
  EXPECT_EQ(run.column_int(13), 30);
  EXPECT_EQ(run.column_text(14), o.model_path.string());
  EXPECT_EQ(run.column_text(15), o.model.payload_hash);
  EXPECT_NE(run.column_text(16).find("\"content_hash\": \"hash-synthetic\""), std::string::npos);
  EXPECT_NE(run.column_text(16).find("\"rows_used\": 2000"), std::string::npos);
  EXPECT_NE(run.column_text(17).find("\"physical\": {\"dx\": "), std::string::npos);
  EXPECT_EQ(run.column_int(18), 1);
  EXPECT_EQ(run.column_int(19), 3);
  EXPECT_GT(run.column_double(20), 0.0);
  EXPECT_FALSE(run.is_null(21));
  EXPECT_NE(run.column_text(22).find("  hidden: [32, 32]\n"), std::string::npos);
  EXPECT_FALSE(run.column_text(23).empty());
  EXPECT_FALSE(run.column_text(24).empty());

  Statement epochs(db,
                   "SELECT epoch, train_loss, validation_loss, learning_rate, samples_per_s, wall_s FROM"
                   " training_epoch WHERE run_id = ? ORDER BY epoch");
  epochs.bind(1, o.run_id);
  int n = 0;
  double best_val = 1e300;
  int best_at = 0;
  while (epochs.step()) {
    ++n;
    EXPECT_EQ(epochs.column_int(0), n);
    EXPECT_GT(epochs.column_double(1), 0.0);
    EXPECT_EQ(epochs.column_double(3), 0.01);
    EXPECT_GT(epochs.column_double(4), 0.0);
    EXPECT_GT(epochs.column_double(5), 0.0);
    if (epochs.column_double(2) < best_val) {
      best_val = epochs.column_double(2);
      best_at = n;
    }
  }
  EXPECT_EQ(n, 30);
  EXPECT_EQ(best_at, best);  // the kept model is the best validation epoch

  // The model file holds exactly the kept weights, the training split's scalers and provenance.
  const nn::ModelFile m = nn::read_model_file(o.model_path);
  EXPECT_EQ(m.payload_hash, o.model.payload_hash);
  EXPECT_EQ(m.arch.kind, NetworkKind::kFcn);
  EXPECT_EQ(m.arch.hidden, (std::vector<int>{32, 32}));
  ASSERT_EQ(m.weights.size(), o.model.weights.size());
  for (const auto& [name, w] : o.model.weights) EXPECT_EQ(m.weights.at(name), w) << name;
  EXPECT_EQ(m.input_scaler.mean, o.model.input_scaler.mean);
  EXPECT_EQ(m.output_scaler.scale, o.model.output_scaler.scale);
  EXPECT_NE(m.provenance_json.find("\"needlesteer study studies/synthetic.yaml\", \"needlesteer train "),
            std::string::npos)
      << m.provenance_json;
  EXPECT_NE(m.provenance_json.find("\"run_id\": " + std::to_string(o.run_id)), std::string::npos);
  EXPECT_NE(m.provenance_json.find("\"best_epoch\": " + std::to_string(best)), std::string::npos);
}

TEST(TrainingRun, SameDataSeedAndThreadsGiveTheSameWeightsBitForBit) {
  ScratchDir dir("learn");
  const auto file = small_dataset_and_training_file(dir);
  const RunOutcome a = train(file);
  const RunOutcome b = train(file);
  const RunOutcome c = train(file, {"train.seed=4"});
  ASSERT_EQ(a.model.weights.size(), 6u);  // hidden.0, hidden.1, out: weight + bias
  for (const auto& [name, w] : a.model.weights) {
    EXPECT_EQ(b.model.weights.at(name), w) << name;
    EXPECT_NE(c.model.weights.at(name), w) << name;
  }
  EXPECT_EQ(a.final_loss, b.final_loss);
  EXPECT_EQ(a.model.payload_hash, b.model.payload_hash);
  EXPECT_NE(a.run_id, b.run_id);  // two rows
}

TEST(TrainingRun, RfcnTrainsAndEarlyStoppingKeepsTheBestEpoch) {
  ScratchDir dir("learn");
  const auto file = small_dataset_and_training_file(dir);
  const RunOutcome o = train(
      file, {"network.kind=rfcn", "network.width=16", "network.blocks=2", "optimizer.epochs=40", "optimizer.patience=2",
             "optimizer.learning_rate=0.05", "optimizer.schedule.kind=step", "optimizer.schedule.step_epochs=5"});
  EXPECT_EQ(o.status, "done");
  EXPECT_EQ(o.model.arch.kind, NetworkKind::kRfcn);
  EXPECT_EQ(o.model.weights.count("blocks.1.fc2.weight"), 1u);
  EXPECT_GE(o.best_epoch, 1);
  EXPECT_LE(o.epochs_run - o.best_epoch, 2);
  if (o.epochs_run < 40) {
    EXPECT_EQ(o.epochs_run - o.best_epoch, 2);  // stopped by patience
  }
  EXPECT_LT(o.final_loss, o.initial_loss);
}

TEST(TrainingRun, AStopRequestKeepsTheBestModelSoFarAndStoresInterrupted) {
  ScratchDir dir("learn");
  make_dataset_db(dir / "data.sqlite", SyntheticStudy{});
  const auto file = write_file(dir / "small.yaml", small_training_yaml());
  const StopFlag stop{true};  // raised before the first batch: no epoch finishes
  const RunOutcome o = train(file, {}, &stop);
  EXPECT_EQ(o.status, "interrupted");
  EXPECT_EQ(o.epochs_run, 0);
  EXPECT_EQ(o.best_epoch, 0);
  EXPECT_EQ(o.final_loss, o.initial_loss);  // the initial network is the best so far
  EXPECT_TRUE(std::filesystem::exists(o.model_path));
  Database db(dir / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run WHERE status = 'interrupted' AND best_epoch IS NULL"
                         " AND epochs_run = 0 AND model_hash IS NOT NULL"),
            1);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_epoch"), 0);
}

TEST(TrainingRun, RefusesAForeignOutputDatabaseAndTooFewInsertions) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 2;
  make_dataset_db(dir / "data.sqlite", s);
  {
    Database foreign(dir / "foreign.sqlite", Database::Mode::kReadWriteCreate);
    foreign.exec("CREATE TABLE t (x);");
  }
  const auto file = write_file(dir / "small.yaml", small_training_yaml());
  EXPECT_THROW(train(file, {"output.database=foreign.sqlite"}), InputError);
  try {
    train(file);
    ADD_FAILURE() << "2 insertions cannot be split";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few to split"), std::string::npos) << e.what();
  }
  Database db(dir / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run"), 0);  // refused before any row
}

}  // namespace
}  // namespace needlesteer::learn
