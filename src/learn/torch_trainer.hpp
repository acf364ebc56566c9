#pragma once
#include "core/layers.hpp"
// The fcn / rfcn networks in libtorch and their Adam training (paper III.C), behind a header
// without torch includes (libtorch's headers are slow to compile; only torch_trainer.cpp and
// torch_import.cpp include them). Parameter names are exactly
// schema/model_format.md's (hidden.K.*, out.* / inp.*, blocks.K.fc1.*, blocks.K.fc2.*, out.*), so
// weights() maps 1:1 onto nn::Weights (float32 row-major [out x in], biases [n x 1]).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "learn/split.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {

/// Standardized samples as float32 tensors, made once and reused every epoch.
class TensorSet {
 public:
  TensorSet(const RowMatrixXf& inputs, const RowMatrixXf& outputs);  // n x 14, n x 6 (copied)
  explicit TensorSet(const PartData& part) : TensorSet(part.inputs, part.outputs) {}
  ~TensorSet();
  TensorSet(TensorSet&&) noexcept;
  TensorSet& operator=(TensorSet&&) noexcept;
  std::int64_t rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend class TorchTrainer;
};

/// RMSE (eq. 14) of standardized outputs: overall, and per output.
struct Rmse {
  double overall = 0.0;
  Eigen::VectorXd per_output;  // 6
};

struct TrainerOptions {
  double learning_rate = 1e-3;
  double weight_decay = 0.0;
  int batch_size = 256;
  std::uint64_t seed = 1;  // torch::manual_seed before the weights are initialised
  int threads = 1;         // torch::set_num_threads and OpenBLAS's threads (process-wide); >= 1
};

/// One network and its Adam optimizer. Not thread-safe; libtorch's seed and thread count are
/// process-wide, so keep one trainer training at a time for bit-exact reproducibility.
class TorchTrainer {
 public:
  /// Builds the network of `arch` (PyTorch's default initialisation from `options.seed`).
  TorchTrainer(const nn::Architecture& arch, const TrainerOptions& options);
  ~TorchTrainer();
  TorchTrainer(const TorchTrainer&) = delete;
  TorchTrainer& operator=(const TorchTrainer&) = delete;

  void set_learning_rate(double rate);
  /// One pass over `data` in mini-batches taken in `order` (a permutation of its rows). Returns
  /// the mean batch RMSE, or nothing when `stop` was raised (the rest of the epoch abandoned).
  std::optional<double> train_epoch(const TensorSet& data, const std::vector<std::int64_t>& order,
                                    const std::atomic<bool>* stop = nullptr);
  /// RMSE over all of `data` (no gradients).
  Rmse evaluate(const TensorSet& data);
  /// The network on standardized inputs (n x 14) -> standardized outputs (n x 6).
  RowMatrixXf forward(const RowMatrixXf& inputs);

  nn::Weights weights() const;
  /// Copies `weights` into the network: every parameter must be present with its shape
  /// (InvariantError otherwise; check imports with nn::expected_tensors first).
  void set_weights(const nn::Weights& weights);
  std::int64_t parameter_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace needlesteer::learn
