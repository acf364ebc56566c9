#pragma once
#include "core/layers.hpp"
// One `needlesteer train` run: data -> split -> scalers -> Adam epochs with early stopping ->
// the model file and the training_run / training_epoch rows; or, with an import module, the
// module's weights evaluated and stored instead of trained.
#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

#include "core/trial.hpp"
#include "learn/split.hpp"
#include "learn/training_loader.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {

struct RunOptions {
  std::ostream* log = nullptr;          // progress and messages (stderr); null: quiet
  const StopFlag* stop = nullptr;       // raised by SIGINT/SIGTERM: the epoch is abandoned
  std::string command_line;             // the `needlesteer train ...` command, for the provenance
  std::filesystem::path import_module;  // non-empty: --import MODULE.pt instead of training
};

struct RunOutcome {
  std::int64_t run_id = 0;
  std::string status;  // done | interrupted | imported
  std::filesystem::path database, model_path;
  double initial_loss = 0.0;  // test RMSE (standardized) before training (NaN: imported)
  double final_loss = 0.0;    // test RMSE (standardized) of the kept model
  int best_epoch = 0;         // 1-based; 0: no epoch finished (or imported)
  int epochs_run = 0;
  std::array<std::int64_t, kParts> samples{};
  std::array<int, kParts> insertions{};
  Eigen::VectorXd test_rmse;  // per output, physical units (m, rad)
  nn::ModelFile model;        // as written
};

/// Runs the training `spec` describes. InputError for bad input (no samples, a database that
/// is not ours, a bad module); StoreError / other exceptions for runtime failures.
RunOutcome run_training(const TrainingSpec& spec, const RunOptions& options);

/// Adds (or replaces) the guard of the model file `model`: fitted as `needlesteer train` fits it
/// (the training file's data, split and seed; `guard:`), in the model's own standardized inputs,
/// and written back with the same weights and a provenance that records `command_line`. For a
/// model trained before guards existed (`needlesteer train FILE --guard-for MODEL`).
nn::ModelFile add_guard(const TrainingSpec& spec, const std::filesystem::path& model, const RunOptions& options);

/// The guard fitted on a prepared split (training and validation parts; `guard:`; `seed`: its k-means').
nn::InputGuard fit_guard(const PreparedData& data, const GuardTrainingConfig& guard, std::uint64_t seed);

/// The architecture `network:` describes.
nn::Architecture architecture_of(const NetworkConfig& network);
/// network.layout as the nn layer's enum (InputError for a name it does not know).
nn::InputLayout network_layout(const NetworkConfig& network);

}  // namespace needlesteer::learn
