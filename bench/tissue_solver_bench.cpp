// Tissue solver timings: numeric factorization and solve per backend, assembly, and one full
// tissue MM + free-motion step with the factorization-reuse policy, for gels of about 1k, 4k,
// 16k and 64k tetrahedra. Run:
//   build/<dir>/bench/tissue_solver_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "fem/tissue_system.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::sim {
namespace {

// Gel boxes of 12 x 8 x 8 cm; cells chosen for ~1k, 4k, 16k, 64k tets (6 per cell).
MeshConfig gel_config(int size_index) {
  static constexpr int kCells[4][3] = {{8, 5, 5}, {12, 8, 7}, {20, 12, 11}, {30, 19, 19}};
  MeshConfig c;
  c.cells_x = kCells[size_index][0];
  c.cells_y = kCells[size_index][1];
  c.cells_z = kCells[size_index][2];
  return c;
}

std::shared_ptr<const TissueModel> gel_model(int size_index) {
  const TetMesh mesh = make_box_mesh(gel_config(size_index));
  return std::make_shared<const TissueModel>(mesh, TissueMaterial{}, mesh.nodes_with_tag("x+"));
}

const char* kBackends[3] = {"eigen-ldlt", "cholmod-simplicial", "cholmod-supernodal"};

void set_labels(benchmark::State& state, const TissueModel& m) {
  state.counters["tets"] = m.num_tets();
  state.counters["dofs"] = m.num_free_dofs();
}

void BM_Factorize(benchmark::State& state) {
  const auto m = gel_model(static_cast<int>(state.range(0)));
  TissueSolverOptions o;
  o.backend = kBackends[state.range(1)];
  o.refactor_every = 1;
  TissueSystem sys(m, o, 0.02);
  TissueState s = TissueState::at_rest(*m);
  sys.assemble(s, Vec3::Zero());
  SparseSolver solver(sparse_backend_from_name(o.backend, m->num_free_dofs()));
  solver.analyze(sys.system_matrix());
  for (auto _ : state) solver.factorize(sys.system_matrix());
  set_labels(state, *m);
  state.SetLabel(o.backend);
}

void BM_Solve(benchmark::State& state) {
  const auto m = gel_model(static_cast<int>(state.range(0)));
  TissueSolverOptions o;
  o.backend = kBackends[state.range(1)];
  SparseSolver solver(sparse_backend_from_name(o.backend, m->num_free_dofs()));
  TissueSystem sys(m, o, 0.02);
  TissueState s = TissueState::at_rest(*m);
  sys.assemble(s, Vec3(0, -9.81, 0));
  solver.analyze(sys.system_matrix());
  solver.factorize(sys.system_matrix());
  Eigen::VectorXd x(m->num_free_dofs());
  for (auto _ : state) {
    solver.solve(sys.rhs(), x);
    benchmark::DoNotOptimize(x.data());
  }
  set_labels(state, *m);
  state.SetLabel(o.backend);
}

// Rotations + forces + A fill, no factorization.
void BM_Assemble(benchmark::State& state) {
  const auto m = gel_model(static_cast<int>(state.range(0)));
  TissueSolverOptions o;
  o.refactor_every = 1 << 30;
  o.refactor_rotation_threshold = 10;
  TissueSystem sys(m, o, 0.02);
  TissueState s = TissueState::at_rest(*m);
  sys.assemble(s, Vec3(0, -9.81, 0));
  for (auto _ : state) sys.assemble(s, Vec3(0, -9.81, 0));
  set_labels(state, *m);
}

// One tissue step (MM + free motion + integrate) with the default reuse policy, in a gel
// sagging under gravity (the elements rotate, PCG works).
void BM_Step(benchmark::State& state) {
  const auto m = gel_model(static_cast<int>(state.range(0)));
  TissueSystem sys(m, TissueSolverOptions{}, 0.02);
  TissueState s = TissueState::at_rest(*m);
  long steps = 0, pcg = 0;
  for (auto _ : state) {
    sys.assemble(s, Vec3(0, -9.81, 0));
    sys.integrate(s, sys.solve_free_motion());
    ++steps;
    pcg += sys.stats().pcg_iterations;
  }
  set_labels(state, *m);
  state.counters["pcg_iters"] = static_cast<double>(pcg) / static_cast<double>(steps);
  state.counters["refactors"] = static_cast<double>(sys.factorization_count());
  state.SetLabel(std::string(sparse_backend_name(sparse_backend_from_name("auto", m->num_free_dofs()))));
}

BENCHMARK(BM_Factorize)->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Assemble)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace needlesteer::sim
BENCHMARK_MAIN();
