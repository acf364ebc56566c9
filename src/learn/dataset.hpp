#pragma once
#include "core/layers.hpp"
// The learning samples of one or more results databases (view `dataset_sample`,
// schema/results.sql): inputs (14: EEF pose m/rad, T) and outputs (6: Delta X m/rad) per row,
// grouped by insertion (database, variant, trial index).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learn/training_config.hpp"
#include "nn/input_layout.hpp"

namespace needlesteer::learn {

/// The paper layout's sample columns, in model order (nn::default_input_names / default_output_names).
inline constexpr int kSampleInputs = 14;
inline constexpr int kSampleOutputs = 6;

struct Insertion {
  int database = 0;  // index into Dataset::databases
  std::string variant;
  int trial_index = 0;
  auto operator<=>(const Insertion&) const = default;
};

/// What one database contributed (for datasets_json and the model's provenance).
struct DatabaseUse {
  std::filesystem::path path;
  std::string study_name, study_source_path, content_hash;
  std::int64_t rows_read = 0;  // rows of the matching trials
  std::int64_t rows_used = 0;  // after data.every and data.max_samples
  int insertions = 0;          // insertions with at least one used row
};

struct Dataset {
  nn::InputLayout layout = nn::InputLayout::kPaper;
  Eigen::MatrixXd inputs;              // n x the layout's inputs (m, rad)
  Eigen::MatrixXd outputs;             // n x 6 (m, rad; the layout's frame)
  std::vector<int> insertion_of;       // n: index into `insertions`
  std::vector<Insertion> insertions;   // sorted (database, variant, trial index)
  std::vector<DatabaseUse> databases;  // in data.databases order

  std::int64_t rows() const { return inputs.rows(); }
};

/// Reads the samples `data` selects from `paths` (data.databases, resolved). Every database
/// must be a needlesteer results database holding a study (InputError otherwise); a variant in
/// data.variants that no database has, or no sample at all, is an InputError naming the key.
/// `seed` draws the data.max_samples subset. Deterministic: row order is (database, trial, step).
/// The rows are in `layout` (nn/input_layout.hpp); the label window averages world Delta X,
/// which then goes into the sample's own frame. A layout needing geometry the samples lack
/// (made before results schema 5) is an InputError naming the database.
Dataset load_dataset(const DataConfig& data, const std::vector<std::filesystem::path>& paths, std::uint64_t seed,
                     nn::InputLayout layout = nn::InputLayout::kPaper);

}  // namespace needlesteer::learn
