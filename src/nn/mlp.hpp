#pragma once
#include "core/layers.hpp"
// The inverse model's forward pass in float32 (no libtorch): the fcn / rfcn networks of a model
// file with its scalers (float64) around them. Eigen storage; the layers run an AVX2 kernel
// where the CPU has one (nn/dense_kernel.hpp). Allocation-free after construction; not
// thread-safe (one per controller).
#include <vector>

#include <Eigen/Core>

#include "nn/dense_kernel.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::nn {

class InverseModel {
 public:
  explicit InverseModel(const ModelFile& model);
  /// The unscaled output (6: Delta X in the layout's frame, m, rad) of the unscaled input
  /// (architecture().input_size values: the layout's, nn/input_layout.hpp).
  Eigen::Matrix<double, 6, 1> predict(const Eigen::Ref<const Eigen::VectorXd>& input);
  /// The network alone on a standardized input (for tests against libtorch).
  const Eigen::VectorXf& forward_scaled(const Eigen::VectorXf& z);
  const Architecture& architecture() const;

 private:
  // One linear layer, zero-padded to the kernel's blocks (nn/dense_kernel.hpp). Padded rows have
  // zero weights and bias, so padded activations are 0 after every layer (relu(0) = 0 and the
  // residual adds 0): the next layer's padded columns multiply zeros.
  struct Dense {
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w;  // rows_p x cols_p
    Eigen::VectorXf b;                                                        // rows_p
  };
  // y = relu?(d.w x + d.b [+ residual]); residual may be &y.
  void apply(const Dense& d, const Eigen::VectorXf& x, const Eigen::VectorXf* residual, Eigen::VectorXf& y, bool relu);
  void run();  // z_ -> y_

  Architecture arch_;
  Eigen::VectorXd in_mean_, in_scale_;
  Eigen::Matrix<double, 6, 1> out_mean_, out_scale_;
  std::vector<Dense> layers_;         // fcn: hidden.0 .. hidden.n-1, out; rfcn: inp, fc1 fc2 per block, out
  std::vector<Eigen::VectorXf> act_;  // fcn: one per hidden layer; rfcn: x and the block's inner relu(fc1 x)
  Eigen::VectorXf z_, y_;             // padded network input and output
  Eigen::VectorXf out_;               // the first output_size of y_ (forward_scaled's result)
  detail::DenseKernel kernel_;
  bool reverse_ = false;  // the row order flips every call (dense_kernel.hpp)
};

}  // namespace needlesteer::nn
