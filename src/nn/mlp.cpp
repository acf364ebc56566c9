#include "nn/mlp.hpp"
#include "core/layers.hpp"

#include <string>

#include "core/error.hpp"

namespace needlesteer::nn {

namespace {

int padded(Eigen::Index n, int block) { return static_cast<int>((n + block - 1) / block * block); }

std::string shape_text(Eigen::Index rows, Eigen::Index cols) {
  return "[" + std::to_string(rows) + ", " + std::to_string(cols) + "]";
}

// A model built in memory (by training) has not been through read_model_file's checks.
const Weights::mapped_type& tensor(const ModelFile& m, const std::string& name, Eigen::Index rows, Eigen::Index cols) {
  const auto it = m.weights.find(name);
  if (it == m.weights.end()) throw InputError("InverseModel", "missing tensor " + name);
  if (it->second.rows() != rows || it->second.cols() != cols)
    throw InputError("InverseModel", "tensor " + name + " is " + shape_text(it->second.rows(), it->second.cols()) +
                                         ", expected " + shape_text(rows, cols));
  return it->second;
}

}  // namespace

InverseModel::InverseModel(const ModelFile& model) : arch_(model.arch), kernel_(detail::best_dense_kernel()) {
  const InputLayout layout = model_layout(model);
  if (arch_.input_size != layout_input_size(layout) || arch_.output_size != kModelOutputs)
    throw InputError("InverseModel", "layout " + std::to_string(arch_.input_size) + " -> " +
                                         std::to_string(arch_.output_size) + ", expected " +
                                         std::to_string(layout_input_size(layout)) + " -> " +
                                         std::to_string(kModelOutputs) + " (" + std::string(layout_name(layout)) + ")");
  const auto check_scaler = [](const StandardScaler& s, int n, const char* name) {
    if (s.mean.size() != n || s.scale.size() != n)
      throw InputError("InverseModel", std::string(name) + " has " + std::to_string(s.mean.size()) + " means and " +
                                           std::to_string(s.scale.size()) + " scales, expected " + std::to_string(n));
  };
  check_scaler(model.input_scaler, arch_.input_size, "input_scaler");
  check_scaler(model.output_scaler, kModelOutputs, "output_scaler");
  in_mean_ = model.input_scaler.mean;
  in_scale_ = model.input_scaler.scale;
  out_mean_ = model.output_scaler.mean;
  out_scale_ = model.output_scaler.scale;

  // expected_tensors gives the layers in forward order, weight then bias (and refuses a kind).
  const auto names = expected_tensors(arch_);
  for (std::size_t i = 0; i < names.size(); i += 2) {
    const std::vector<int>& shape = names[i].second;
    if (shape[0] < 1 || shape[1] < 1)
      throw InputError("InverseModel", "layer " + names[i].first + " has shape " + shape_text(shape[0], shape[1]));
    const auto& w = tensor(model, names[i].first, shape[0], shape[1]);
    const auto& b = tensor(model, names[i + 1].first, shape[0], 1);
    Dense d;
    d.w.setZero(padded(w.rows(), detail::kRowBlock), padded(w.cols(), detail::kColBlock));
    d.w.topLeftCorner(w.rows(), w.cols()) = w;
    d.b.setZero(d.w.rows());
    d.b.head(b.rows()) = b.col(0);
    layers_.push_back(std::move(d));
  }
  // A layer's padded input is the previous layer's padded output: both round the width up alike.
  for (std::size_t k = 1; k < layers_.size(); ++k)
    NS_CHECK(layers_[k].w.cols() == layers_[k - 1].w.rows(), "InverseModel: padded widths disagree");

  z_.setZero(layers_.front().w.cols());
  y_.setZero(layers_.back().w.rows());
  out_.setZero(arch_.output_size);
  if (arch_.kind == NetworkKind::kFcn) {
    for (std::size_t k = 0; k + 1 < layers_.size(); ++k) act_.push_back(Eigen::VectorXf::Zero(layers_[k].w.rows()));
  } else {
    act_.assign(2, Eigen::VectorXf::Zero(layers_.front().w.rows()));
  }
}

void InverseModel::apply(const Dense& d, const Eigen::VectorXf& x, const Eigen::VectorXf* residual, Eigen::VectorXf& y,
                         bool relu) {
  kernel_(d.w.data(), static_cast<int>(d.w.rows()), static_cast<int>(d.w.cols()), x.data(), d.b.data(),
          residual ? residual->data() : nullptr, y.data(), relu, reverse_);
}

void InverseModel::run() {
  if (arch_.kind == NetworkKind::kFcn) {
    const Eigen::VectorXf* x = &z_;
    for (std::size_t k = 0; k + 1 < layers_.size(); ++k) {
      apply(layers_[k], *x, nullptr, act_[k], true);
      x = &act_[k];
    }
    apply(layers_.back(), *x, nullptr, y_, false);
  } else {
    Eigen::VectorXf& x = act_[0];
    Eigen::VectorXf& t = act_[1];
    apply(layers_.front(), z_, nullptr, x, true);
    for (std::size_t k = 1; k + 1 < layers_.size(); k += 2) {  // x = relu(x + fc2(relu(fc1(x))))
      apply(layers_[k], x, nullptr, t, true);
      apply(layers_[k + 1], t, &x, x, true);
    }
    apply(layers_.back(), x, nullptr, y_, false);
  }
  reverse_ = !reverse_;
}

Eigen::Matrix<double, 6, 1> InverseModel::predict(const Eigen::Ref<const Eigen::VectorXd>& input) {
  NS_CHECK(input.size() == arch_.input_size, "InverseModel::predict: input size " + std::to_string(input.size()) +
                                                 ", expected " + std::to_string(arch_.input_size));
  z_.head(arch_.input_size) = (input - in_mean_).cwiseQuotient(in_scale_).cast<float>();
  run();
  return out_mean_ + out_scale_.cwiseProduct(y_.head<kModelOutputs>().cast<double>());
}

const Eigen::VectorXf& InverseModel::forward_scaled(const Eigen::VectorXf& z) {
  NS_CHECK(z.size() == arch_.input_size, "InverseModel::forward_scaled: input size " + std::to_string(z.size()) +
                                             ", expected " + std::to_string(arch_.input_size));
  z_.head(arch_.input_size) = z;
  run();
  out_ = y_.head(arch_.output_size);
  return out_;
}

const Architecture& InverseModel::architecture() const { return arch_; }

}  // namespace needlesteer::nn
