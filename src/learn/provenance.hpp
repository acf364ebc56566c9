#pragma once
#include "core/layers.hpp"
// The JSON texts of a run: datasets_json and test_rmse_json (training_run columns) and the
// model file's provenance (schema/model_format.md: commands, training run, datasets).
#include <string>
#include <vector>

#include "io/json.hpp"
#include "learn/dataset.hpp"
#include "learn/torch_trainer.hpp"

namespace needlesteer::learn {

/// [{path, study, study_source_path, content_hash, rows_read, rows_used, insertions}, ...]
io::Json datasets_value(const std::vector<DatabaseUse>& databases);
/// datasets_value as training_run.datasets_json stores it.
std::string datasets_json(const std::vector<DatabaseUse>& databases);

/// {"overall_standardized": r, "standardized": {dx: .., ...}, "physical": {dx: m, ..., drz: rad},
/// "physical_units": ...}: per output (named as the layout names them) the standardized and the
/// physical (m, rad) test RMSE (physical = standardized x output scale: the scaler is affine).
io::Json test_rmse_value(const Rmse& standardized, const nn::StandardScaler& output_scaler,
                         const std::vector<std::string>& output_names);
/// test_rmse_value as training_run.test_rmse_json stores it.
std::string test_rmse_json(const Rmse& standardized, const nn::StandardScaler& output_scaler,
                           const std::vector<std::string>& output_names);

/// The commands that made the data (`needlesteer study <source path>`, once per study) and the
/// model (`command_line`), in that order.
std::vector<std::string> provenance_commands(const std::vector<DatabaseUse>& databases,
                                             const std::string& command_line);

/// The model file's provenance object as text: program_version, git_revision, created_at,
/// commands, and `training` (the run: id, database, losses, split counts, datasets, config).
std::string provenance_json(const std::vector<std::string>& commands, io::Json training);

/// `needlesteer train ...` as this process was started (/proc/self/cmdline, shell-quoted where
/// needed); `fallback` where that cannot be read.
std::string this_command_line(const std::string& fallback);

}  // namespace needlesteer::learn
