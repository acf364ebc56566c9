#pragma once
#include "core/layers.hpp"
// Shared by the nn tests: random models (PyTorch's default init, so activations stay O(1)), a
// naive double-precision reference forward pass, and a scratch directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::nn::testing {

inline Architecture fcn(std::vector<int> hidden) {
  Architecture a;
  a.kind = NetworkKind::kFcn;
  a.hidden = std::move(hidden);
  return a;
}

inline Architecture rfcn(int width, int blocks) {
  Architecture a;
  a.kind = NetworkKind::kRfcn;
  a.hidden.clear();
  a.width = width;
  a.blocks = blocks;
  return a;
}

/// Weights uniform in +-1/sqrt(fan_in) (nn.Linear's init), scalers with spread-out means and
/// scales, a provenance with nesting, escapes and UTF-8.
/// `layout` sets the input size and the names (nn/input_layout.hpp).
inline ModelFile random_model(const Architecture& architecture, std::uint64_t seed,
                              InputLayout layout = InputLayout::kPaper) {
  Rng r(seed);
  ModelFile m;
  Architecture arch = architecture;
  arch.input_size = layout_input_size(layout);
  m.arch = arch;
  m.inputs = layout_input_names(layout);
  m.outputs = layout_output_names(layout);
  double bound = 1.0;
  for (const auto& [name, shape] : expected_tensors(arch)) {
    if (shape.size() == 2) bound = 1.0 / std::sqrt(static_cast<double>(shape[1]));
    Weights::mapped_type w(shape[0], shape.size() == 2 ? shape[1] : 1);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = static_cast<float>(r.uniform(-bound, bound));
    m.weights.emplace(name, std::move(w));
  }
  auto scaler = [&](int n) {
    StandardScaler s;
    s.mean.resize(n);
    s.scale.resize(n);
    for (int i = 0; i < n; ++i) {
      s.mean[i] = r.normal(0.0, 0.1);
      s.scale[i] = r.uniform(0.01, 2.0);
    }
    return s;
  };
  m.input_scaler = scaler(arch.input_size);
  m.output_scaler = scaler(arch.output_size);
  m.provenance_json =
      R"({"program_version": "0.1.0", "git_revision": "0123456789ab", "created_at": "2025-01-01T00:00:00Z",)"
      R"( "commands": ["needlesteer study studies/dataset_gel.yaml", "needlesteer train t.yaml"],)"
      R"( "training": {"lr": 1e-3, "epochs": 200, "losses": [0.5, 0.25, -1.5E-7], "ok": true, "none": null,)"
      R"( "note": "tab\t quote\" backslash\\ unicode \u00e9 é"}})";
  return m;
}

/// The network on a standardized input, in double, with plain loops over the file's tensors.
inline std::vector<double> reference_forward(const ModelFile& m, const std::vector<double>& z) {
  auto linear = [&](const std::string& name, const std::vector<double>& x) {
    const auto& w = m.weights.at(name + ".weight");
    const auto& b = m.weights.at(name + ".bias");
    std::vector<double> y(static_cast<std::size_t>(w.rows()));
    for (Eigen::Index i = 0; i < w.rows(); ++i) {
      double s = b(i, 0);
      for (Eigen::Index j = 0; j < w.cols(); ++j) s += static_cast<double>(w(i, j)) * x[static_cast<std::size_t>(j)];
      y[static_cast<std::size_t>(i)] = s;
    }
    return y;
  };
  auto relu = [](std::vector<double> v) {
    for (double& x : v) x = x > 0.0 ? x : 0.0;
    return v;
  };
  std::vector<double> x = z;
  if (m.arch.kind == NetworkKind::kFcn) {
    for (std::size_t k = 0; k < m.arch.hidden.size(); ++k) x = relu(linear("hidden." + std::to_string(k), x));
  } else {
    x = relu(linear("inp", x));
    for (int k = 0; k < m.arch.blocks; ++k) {
      const std::string b = "blocks." + std::to_string(k);
      const std::vector<double> u = linear(b + ".fc2", relu(linear(b + ".fc1", x)));
      for (std::size_t i = 0; i < x.size(); ++i) x[i] += u[i];
      x = relu(x);
    }
  }
  return linear("out", x);
}

/// A fresh directory per test, removed afterwards.
class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("needlesteer_nn_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace needlesteer::nn::testing
