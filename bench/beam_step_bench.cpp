// Needle (13-node beam) per-step cost: assemble M, K, f + factorize A_ff + free motion + G,
// and the solve of one right-hand side alone; the needle's factorization dense and banded.
//   build/<dir>/bench/beam_step_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "fem/beam_static.hpp"
#include "fem/beam_system.hpp"

namespace needlesteer::fem {
namespace {

BeamState bent_state(const BeamModel& m) {
  BeamState s = make_rest_state(m, Pose{});
  Eigen::VectorXd load = Eigen::VectorXd::Zero(m.dofs());
  load(m.dofs() - 5) = m.bending_stiffness() / (m.length() * m.length());
  solve_static(m, s, load);
  return s;
}

void BM_BeamAssembleFactorize(benchmark::State& st) {
  const BeamModel m{NeedleConfig{}};
  const BeamState s = bent_state(m);
  BeamSystem sys(m);
  const Pose end = s.base.moved_by((Vec6() << 4e-5, 0, 0, 0, 1e-3, 0).finished());
  for (auto _ : st) {
    sys.assemble(s, 0.02, end);
    benchmark::DoNotOptimize(sys.free_dv().data());
  }
}
BENCHMARK(BM_BeamAssembleFactorize)->Unit(benchmark::kMicrosecond);

void BM_BeamSolve(benchmark::State& st) {
  const BeamModel m{NeedleConfig{}};
  const BeamState s = bent_state(m);
  BeamSystem sys(m);
  sys.assemble(s, 0.02, s.base);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(m.free_dofs());
  for (auto _ : st) {
    sys.solve_in_place(x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_BeamSolve)->Unit(benchmark::kMicrosecond);

// The needle's factorization as a step uses it: factorize A_ff, solve the free motion, G (6
// columns) and the compliance columns of 8 constraint points (24); arg 0 a dense LDLT (the
// solver before the block-tridiagonal one), arg 1 BeamSystem's block-tridiagonal Cholesky.
void BM_NeedleFactorSolve(benchmark::State& st) {
  const BeamModel m{NeedleConfig{}};
  const BeamState s = bent_state(m);
  BeamSystem sys(m);
  sys.assemble(s, 0.02, s.base);
  const Eigen::MatrixXd a = sys.matrix();
  const Eigen::MatrixXd rhs = Eigen::MatrixXd::Ones(m.free_dofs(), 1 + 6 + 24);
  Eigen::MatrixXd x = rhs;
  Eigen::LDLT<Eigen::MatrixXd> dense(a);
  BlockTridiagonalCholesky banded;
  for (auto _ : st) {
    x = rhs;
    if (st.range(0) == 0) {
      dense.compute(a);
      x = dense.solve(x);
    } else {
      banded.compute(a);
      banded.solve_in_place(x);
    }
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_NeedleFactorSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace needlesteer::fem

BENCHMARK_MAIN();
