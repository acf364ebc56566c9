// The controllers' Eigen forward pass (nn::InverseModel) equals the libtorch networks on the
// same weights, and weights survive the model file and a set_weights round trip.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "core/rng.hpp"
#include "learn/torch_trainer.hpp"
#include "learn/training_run.hpp"
#include "nn/mlp.hpp"
#include "nn/model_file.hpp"
#include "store/store_test_util.hpp"

namespace needlesteer::learn {
namespace {

nn::ModelFile model_of(const nn::Architecture& arch, const nn::Weights& w) {
  nn::ModelFile m;
  m.arch = arch;
  m.inputs = nn::default_input_names();
  m.outputs = nn::default_output_names();
  m.input_scaler = {Eigen::VectorXd::Zero(14), Eigen::VectorXd::Ones(14)};
  m.output_scaler = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6)};
  m.weights = w;
  return m;
}

RowMatrixXf random_inputs(int n, std::uint64_t seed) {
  Rng rng(seed);
  RowMatrixXf z(n, 14);
  for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = static_cast<float>(rng.normal(0.0, 1.5));
  return z;
}

void expect_same_forward(const nn::Architecture& arch) {
  TorchTrainer net(arch, TrainerOptions{});
  const nn::Weights w = net.weights();
  for (const auto& [name, shape] : nn::expected_tensors(arch)) {
    ASSERT_EQ(w.count(name), 1u) << name;  // the parameter names of schema/model_format.md
    EXPECT_EQ(w.at(name).rows(), shape[0]) << name;
    EXPECT_EQ(w.at(name).cols(), shape.size() > 1 ? shape[1] : 1) << name;
  }
  EXPECT_EQ(w.size(), nn::expected_tensors(arch).size());
  const RowMatrixXf z = random_inputs(200, 5);
  const RowMatrixXf torch_y = net.forward(z);
  nn::InverseModel eigen(model_of(arch, w));
  // Relative to each output vector's size (max |y_j|): float32 sums in another order differ by
  // a few ulps of the terms, so an element near 0 has no meaningful relative error of its own.
  double worst = 0.0;
  for (Eigen::Index r = 0; r < z.rows(); ++r) {
    const Eigen::VectorXf zr = z.row(r).transpose();
    const Eigen::VectorXf ye = eigen.forward_scaled(zr);
    const Eigen::VectorXf yt = torch_y.row(r).transpose();
    worst = std::max(worst, static_cast<double>((ye - yt).cwiseAbs().maxCoeff() / yt.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-5) << network_kind_name(arch.kind);
}

TEST(ForwardEquality, EigenFcnEqualsLibtorchOn200Inputs) {
  nn::Architecture a;
  a.kind = NetworkKind::kFcn;
  a.hidden = {64, 48, 32};
  expect_same_forward(a);
}

TEST(ForwardEquality, EigenRfcnEqualsLibtorchOn200Inputs) {
  nn::Architecture a;
  a.kind = NetworkKind::kRfcn;
  a.width = 40;
  a.blocks = 3;
  expect_same_forward(a);
}

TEST(ForwardEquality, WeightsRoundTripThroughTheModelFileAndSetWeights) {
  testing::ScratchDir dir("learn");
  nn::Architecture a;
  a.kind = NetworkKind::kRfcn;
  a.width = 24;
  a.blocks = 2;
  TorchTrainer net(a, TrainerOptions{});
  nn::ModelFile m = model_of(a, net.weights());
  nn::write_model_file(dir / "m.nsmodel", m);
  const nn::ModelFile back = nn::read_model_file(dir / "m.nsmodel");
  for (const auto& [name, w] : net.weights()) EXPECT_EQ(back.weights.at(name), w) << name;
  TrainerOptions other;
  other.seed = 99;
  TorchTrainer net2(a, other);
  EXPECT_NE(net2.weights().at("inp.weight"), net.weights().at("inp.weight"));
  net2.set_weights(back.weights);
  const RowMatrixXf z = random_inputs(16, 1);
  EXPECT_EQ(net2.forward(z), net.forward(z));
}

}  // namespace
}  // namespace needlesteer::learn
