// The Eigen forward pass against a naive double-precision reference (the networks of
// schema/model_format.md), the scalers around it, and the dense kernels on their own.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "nn/dense_kernel.hpp"
#include "nn/mlp.hpp"
#include "nn_test_models.hpp"

namespace needlesteer::nn {
namespace {

using testing::fcn;
using testing::random_model;
using testing::reference_forward;
using testing::rfcn;

// max_i |y_i - ref_i| / max_i |ref_i|: float32 rounding, with no blow-up where one entry of
// the reference happens to be near zero.
double relative_error(const Eigen::VectorXf& y, const std::vector<double>& ref) {
  double err = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    err = std::max(err, std::abs(static_cast<double>(y[static_cast<Eigen::Index>(i)]) - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return err / scale;
}

void expect_matches_reference(const Architecture& arch, std::uint64_t seed) {
  const ModelFile m = random_model(arch, seed);
  InverseModel net(m);
  Rng r(seed + 1000);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> z(kModelInputs);
    for (double& v : z) v = r.normal(0.0, 1.5);  // standardized inputs, some far out
    Eigen::VectorXf zf(kModelInputs);
    for (int i = 0; i < kModelInputs; ++i) zf[i] = static_cast<float>(z[static_cast<std::size_t>(i)]);
    // The reference sees the same float32-rounded input the network does.
    for (int i = 0; i < kModelInputs; ++i) z[static_cast<std::size_t>(i)] = zf[i];
    const Eigen::VectorXf& y = net.forward_scaled(zf);
    ASSERT_EQ(y.size(), kModelOutputs);
    worst = std::max(worst, relative_error(y, reference_forward(m, z)));
  }
  EXPECT_LT(worst, 1e-5) << network_kind_name(arch.kind);
}

TEST(NnInverseModel, FcnMatchesTheReference) { expect_matches_reference(fcn({8, 8}), 1); }
TEST(NnInverseModel, FcnWithUnevenWidthsMatchesTheReference) { expect_matches_reference(fcn({13, 24, 5}), 2); }
TEST(NnInverseModel, RfcnMatchesTheReference) { expect_matches_reference(rfcn(16, 3), 3); }
TEST(NnInverseModel, RfcnWithUnevenWidthMatchesTheReference) { expect_matches_reference(rfcn(11, 2), 4); }
TEST(NnInverseModel, RfcnWithoutBlocksMatchesTheReference) { expect_matches_reference(rfcn(16, 0), 5); }
TEST(NnInverseModel, FullSizeFcnMatchesTheReference) { expect_matches_reference(fcn({512, 512, 512}), 6); }

TEST(NnInverseModel, PredictIsTheScaledForward) {
  for (const Architecture& arch : {fcn({8, 8}), rfcn(16, 3)}) {
    const ModelFile m = random_model(arch, 11);
    InverseModel a(m), b(m);
    Rng r(12);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Matrix<double, 14, 1> x;
      for (int i = 0; i < 14; ++i) x[i] = m.input_scaler.mean[i] + m.input_scaler.scale[i] * r.normal();
      const Eigen::Matrix<double, 6, 1> got = a.predict(x);
      const Eigen::VectorXf zf = m.input_scaler.transform(x).cast<float>();
      const Eigen::VectorXd want = m.output_scaler.inverse(b.forward_scaled(zf).cast<double>());
      EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + want.cwiseAbs().maxCoeff()))
          << network_kind_name(arch.kind);
    }
  }
}

TEST(NnInverseModel, RepeatedCallsAreBitIdentical) {  // the row order alternates between calls
  const ModelFile m = random_model(fcn({40, 24}), 13);
  InverseModel net(m);
  Eigen::VectorXf z = Eigen::VectorXf::LinSpaced(kModelInputs, -1.0f, 1.0f);
  const Eigen::VectorXf first = net.forward_scaled(z);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(net.forward_scaled(z), first);
}

TEST(NnInverseModel, KeepsTheArchitecture) {
  const ModelFile m = random_model(rfcn(16, 2), 14);
  const InverseModel net(m);
  EXPECT_EQ(net.architecture().kind, NetworkKind::kRfcn);
  EXPECT_EQ(net.architecture().width, 16);
  EXPECT_EQ(net.architecture().blocks, 2);
}

TEST(NnInverseModel, RefusesAnIncompleteModel) {
  ModelFile m = random_model(fcn({8, 8}), 15);
  m.weights.erase("hidden.1.weight");
  EXPECT_THAT([&] { InverseModel net(m); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("missing tensor hidden.1.weight")));
  m = random_model(fcn({8, 8}), 15);
  m.weights.at("out.weight") = Weights::mapped_type::Zero(6, 7);
  EXPECT_THAT([&] { InverseModel net(m); }, ::testing::ThrowsMessage<InputError>(
                                                ::testing::HasSubstr("tensor out.weight is [6, 7], expected [6, 8]")));
  m = random_model(fcn({8, 8}), 15);
  m.input_scaler.mean.resize(13);
  EXPECT_THROW(InverseModel{m}, InputError);
}

// ---- the kernels -----------------------------------------------------------------------------

// y = relu?(W x + b [+ r]) in double, W rows x ld.
std::vector<double> dense_reference(const std::vector<float>& w, int rows, int ld, const std::vector<float>& x,
                                    const std::vector<float>& b, const std::vector<float>* r, bool relu) {
  std::vector<double> y(static_cast<std::size_t>(rows));
  for (int i = 0; i < rows; ++i) {
    double s = b[static_cast<std::size_t>(i)] + (r ? (*r)[static_cast<std::size_t>(i)] : 0.0f);
    for (int j = 0; j < ld; ++j)
      s += static_cast<double>(w[static_cast<std::size_t>(i * ld + j)]) * x[static_cast<std::size_t>(j)];
    y[static_cast<std::size_t>(i)] = relu ? std::max(s, 0.0) : s;
  }
  return y;
}

void check_kernel(detail::DenseKernel kernel) {
  Rng rng(21);
  const std::vector<std::pair<int, int>> shapes{{8, 8}, {16, 24}, {64, 512}, {512, 16}};
  for (const auto& [rows, ld] : shapes) {
    std::vector<float> w(static_cast<std::size_t>(rows * ld)), x(static_cast<std::size_t>(ld)),
        b(static_cast<std::size_t>(rows)), r(static_cast<std::size_t>(rows));
    for (float& v : w) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    for (float& v : x) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    for (float& v : b) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    for (float& v : r) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    for (const bool relu : {false, true})
      for (const bool reverse : {false, true}) {
        const auto tol = 1e-6 * std::sqrt(static_cast<double>(ld));
        std::vector<float> y(static_cast<std::size_t>(rows), 99.0f);
        kernel(w.data(), rows, ld, x.data(), b.data(), nullptr, y.data(), relu, reverse);
        const auto plain = dense_reference(w, rows, ld, x, b, nullptr, relu);
        for (int i = 0; i < rows; ++i)
          ASSERT_NEAR(y[static_cast<std::size_t>(i)], plain[static_cast<std::size_t>(i)], tol);
        // With the residual: separate, then in place (y is r, as in the rfcn blocks).
        kernel(w.data(), rows, ld, x.data(), b.data(), r.data(), y.data(), relu, reverse);
        const auto res = dense_reference(w, rows, ld, x, b, &r, relu);
        for (int i = 0; i < rows; ++i)
          ASSERT_NEAR(y[static_cast<std::size_t>(i)], res[static_cast<std::size_t>(i)], tol);
        std::vector<float> in_place = r;
        kernel(w.data(), rows, ld, x.data(), b.data(), in_place.data(), in_place.data(), relu, reverse);
        for (int i = 0; i < rows; ++i)
          ASSERT_NEAR(in_place[static_cast<std::size_t>(i)], res[static_cast<std::size_t>(i)], tol);
      }
  }
}

TEST(NnDenseKernel, GenericMatchesTheReference) { check_kernel(&detail::dense_generic); }

TEST(NnDenseKernel, Avx2MatchesTheReference) {
  if (!detail::dense_avx2()) GTEST_SKIP() << "no AVX2 + FMA on this CPU";
  check_kernel(detail::dense_avx2());
}

TEST(NnDenseKernel, BestIsAvx2WhereAvailable) {
  EXPECT_EQ(detail::best_dense_kernel(), detail::dense_avx2() ? detail::dense_avx2() : &detail::dense_generic);
}

}  // namespace
}  // namespace needlesteer::nn
