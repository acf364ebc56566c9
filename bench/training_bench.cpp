// Training throughput (samples/s) of the paper's networks in libtorch: fcn 3 x 512 and rfcn
// width 256, 3 blocks, Adam, batch 256, on synthetic standardized data (8192 samples, outputs a
// smooth function of the inputs), 1 and 2 threads. One benchmark iteration = one epoch.
//
//   build/release/bench/training_bench --benchmark_counters_tabular=true
//
// On a machine busy with other work, 2 threads can be far slower than 1 (OpenMP's spin-waits
// stall the parallel regions of the small per-batch ops): run it there with
// OMP_WAIT_POLICY=passive, or on an idle machine.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numeric>

#include "core/rng.hpp"
#include "learn/torch_trainer.hpp"

namespace needlesteer::learn {
namespace {

constexpr int kSamples = 8192;

TensorSet synthetic_set() {
  Rng rng(1);
  RowMatrixXf z(kSamples, 14), y(kSamples, 6);
  for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = static_cast<float>(rng.normal());
  for (Eigen::Index r = 0; r < kSamples; ++r)
    for (int j = 0; j < 6; ++j) y(r, j) = std::sin(z(r, j) + 0.5f * z(r, j + 6)) * z(r, 13 - j);
  return TensorSet(z, y);
}

void BM_TrainEpoch(benchmark::State& st, const nn::Architecture& arch) {
  TrainerOptions options;
  options.batch_size = 256;
  options.threads = static_cast<int>(st.range(0));
  TorchTrainer net(arch, options);
  const TensorSet data = synthetic_set();
  std::vector<std::int64_t> order(kSamples);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(2);
  double loss = 0.0;
  for (auto _ : st) {
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.next_u64() % i)]);
    loss = *net.train_epoch(data, order);
    benchmark::DoNotOptimize(loss);
  }
  st.SetItemsProcessed(st.iterations() * kSamples);
  st.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kSamples, benchmark::Counter::kIsRate);
  st.counters["parameters"] = static_cast<double>(net.parameter_count());
  st.counters["loss"] = loss;
}

nn::Architecture fcn512x3() {
  nn::Architecture a;
  a.kind = NetworkKind::kFcn;
  a.hidden = {512, 512, 512};
  return a;
}

nn::Architecture rfcn256x3() {
  nn::Architecture a;
  a.kind = NetworkKind::kRfcn;
  a.width = 256;
  a.blocks = 3;
  return a;
}

// One and two training threads, wall-clock (the threads' work is what is timed).
void on_one_and_two_threads(benchmark::internal::Benchmark* b) {
  b->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
}

BENCHMARK_CAPTURE(BM_TrainEpoch, fcn_512x3, fcn512x3())->Apply(on_one_and_two_threads);
BENCHMARK_CAPTURE(BM_TrainEpoch, rfcn_256x3, rfcn256x3())->Apply(on_one_and_two_threads);

}  // namespace
}  // namespace needlesteer::learn

BENCHMARK_MAIN();
