// The inverse model's forward pass at batch 1 (what the fcn / rfcn controllers call each step):
// InverseModel::predict (scale, float32 network, unscale) with random weights, for the paper's
// FCN 14-512-512-512-6 and an RFCN of width 256 with 3 residual blocks; the FCN's layers
// through Eigen's product alone (the fallback where the CPU has no AVX2 + FMA); and the input
// guard's score of a 24-input layout (controller.guard: standardize, whiten, norm), which a
// guarded step adds to the network's (issue 29: at most 0.01 ms). Run it on one core, with
// repetitions for a median:
//
//   taskset -c 0 build/release/bench/nn_forward_bench --benchmark_repetitions=10
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "nn/dense_kernel.hpp"
#include "nn/input_guard.hpp"
#include "nn/mlp.hpp"

namespace needlesteer::nn {
namespace {

ModelFile random_model(const Architecture& arch) {
  Rng r(42);
  ModelFile m;
  m.arch = arch;
  m.inputs = default_input_names();
  m.outputs = default_output_names();
  double bound = 1.0;
  for (const auto& [name, shape] : expected_tensors(arch)) {
    if (shape.size() == 2) bound = 1.0 / std::sqrt(static_cast<double>(shape[1]));  // nn.Linear's init
    Weights::mapped_type w(shape[0], shape.size() == 2 ? shape[1] : 1);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = static_cast<float>(r.uniform(-bound, bound));
    m.weights.emplace(name, std::move(w));
  }
  m.input_scaler.mean = Eigen::VectorXd::Zero(kModelInputs);
  m.input_scaler.scale = Eigen::VectorXd::Ones(kModelInputs);
  m.output_scaler.mean = Eigen::VectorXd::Zero(kModelOutputs);
  m.output_scaler.scale = Eigen::VectorXd::Ones(kModelOutputs);
  return m;
}

void run_predict(benchmark::State& st, const Architecture& arch) {
  InverseModel net(random_model(arch));
  Eigen::Matrix<double, 14, 1> x = Eigen::Matrix<double, 14, 1>::LinSpaced(-1.0, 1.0);
  for (auto _ : st) {
    const Eigen::Matrix<double, 6, 1> y = net.predict(x);
    benchmark::DoNotOptimize(y.data());
    x[0] += 1e-9;  // a new input each call, as in a trial
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_FcnPredict(benchmark::State& st) {
  Architecture a;
  a.kind = NetworkKind::kFcn;
  a.hidden = {512, 512, 512};
  run_predict(st, a);
}
BENCHMARK(BM_FcnPredict)->Unit(benchmark::kMicrosecond);

void BM_RfcnPredict(benchmark::State& st) {
  Architecture a;
  a.kind = NetworkKind::kRfcn;
  a.width = 256;
  a.blocks = 3;
  run_predict(st, a);
}
BENCHMARK(BM_RfcnPredict)->Unit(benchmark::kMicrosecond);

// The FCN's four layers through detail::dense_generic (Eigen's row-major product).
void BM_FcnLayersEigenOnly(benchmark::State& st) {
  const int sizes[] = {16, 512, 512, 512, 8};  // padded as InverseModel pads them
  std::vector<std::vector<float>> w, b, y;
  Rng r(1);
  for (int k = 0; k < 4; ++k) {
    w.emplace_back(static_cast<std::size_t>(sizes[k] * sizes[k + 1]));
    for (float& v : w.back()) v = static_cast<float>(r.uniform(-0.04, 0.04));
    b.emplace_back(static_cast<std::size_t>(sizes[k + 1]), 0.01f);
    y.emplace_back(static_cast<std::size_t>(sizes[k + 1]));
  }
  std::vector<float> z(16, 0.5f);
  for (auto _ : st) {
    const float* x = z.data();
    for (int k = 0; k < 4; ++k) {
      detail::dense_generic(w[k].data(), sizes[k + 1], sizes[k], x, b[k].data(), nullptr, y[k].data(), k < 3, false);
      x = y[k].data();
    }
    benchmark::DoNotOptimize(y.back().data());
    z[0] += 1e-7f;
  }
}
BENCHMARK(BM_FcnLayersEigenOnly)->Unit(benchmark::kMicrosecond);

// What LearnedController::guard_score does per step after building the input: standardize with
// the input scaler, then per cluster the triangular product and norm (24 inputs: needle-frame-ref;
// 16 clusters: the training file's default).
void BM_GuardScore(benchmark::State& st) {
  constexpr int n = 24, k = 16;
  Rng r(7);
  InputGuard g;
  g.means = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return r.normal(); });
  g.whitening = Eigen::MatrixXd::Zero(k * n, n);
  for (int c = 0; c < k; ++c)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) g.whitening(c * n + i, j) = r.normal();
  g.threshold = 38.0;
  const Eigen::VectorXd mean = Eigen::VectorXd::NullaryExpr(n, [&] { return r.normal(); });
  const Eigen::VectorXd scale = Eigen::VectorXd::NullaryExpr(n, [&] { return r.uniform(0.5, 2.0); });
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0), z(n);
  for (auto _ : st) {
    z = (x - mean).cwiseQuotient(scale);
    double s = g.score(z);
    benchmark::DoNotOptimize(s);
    x[0] += 1e-9;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_GuardScore)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace needlesteer::nn

BENCHMARK_MAIN();
