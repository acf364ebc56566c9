#pragma once
#include "core/layers.hpp"
// The split by insertion (all samples of one trial in the same part, seeded) and the
// standardized float32 matrices the network trains on (scalers fitted on the training part).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "learn/dataset.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {

enum class Part : std::uint8_t { kTrain = 0, kValidation = 1, kTest = 2 };
inline constexpr int kParts = 3;

/// Row-major float32 (rows = samples), the layout libtorch takes without a copy.
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The part of each of `n` insertions: a seeded shuffle, then round(validation x n) and
/// round(test x n) insertions (each at least 1) for validation and test, the rest train.
/// Throws InputError when fewer than 3 insertions (or too few for the fractions) are given.
std::vector<Part> split_insertions(std::size_t n, const SplitConfig& fractions, std::uint64_t seed);

struct PartData {
  RowMatrixXf inputs;   // rows x 14, standardized
  RowMatrixXf outputs;  // rows x 6, standardized
  std::int64_t rows() const { return inputs.rows(); }
};

struct PreparedData {
  nn::StandardScaler input_scaler, output_scaler;
  std::array<PartData, kParts> parts;    // by Part
  std::array<int, kParts> insertions{};  // per part
  const PartData& part(Part p) const { return parts[static_cast<std::size_t>(p)]; }
  std::int64_t samples(Part p) const { return part(p).rows(); }
};

struct Scalers {
  nn::StandardScaler input, output;
};

/// Splits `d` by insertion and standardizes every part with `scalers`, or, when none are
/// given, with StandardScalers fitted on the training part's inputs and outputs only.
PreparedData prepare_data(const Dataset& d, const SplitConfig& fractions, std::uint64_t seed,
                          const std::optional<Scalers>& scalers = std::nullopt);

}  // namespace needlesteer::learn
