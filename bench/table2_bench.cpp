// Table II setting (paper; docs/performance.md#targets): the 960-tet gel (MeshConfig defaults, 10 x 4 x 4 cells), the
// needle inserted straight 10 cm (the largest constraint count, 10 mm spacing), then per-step timings: MM (rotations,
// assembly, factorization or its reuse) and FE (free motion, W, PGS, correction), medians over many steps, and the
// tissue factorization alone in the same run. Also the step time against mesh size (1k .. 64k tets, shorter insertion
// at the big sizes), and with a skin.
//
//   build/<dir>/bench/table2_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/stopwatch.hpp"
#include "fem/beam_model.hpp"
#include "fem/sparse_solver.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_system.hpp"
#include "mesh/box_mesh.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::study {
namespace {

struct Gel {
  std::shared_ptr<const SimModel> model;
  std::unique_ptr<Simulator> sim;
  SimState state;
  double tip_x = 0.0;  // m, nominal tip advance of the base
  StepReport last;

  /// `skin`: a second body as tissue.skin builds it (10 mm, 20 kPa, 5 mm gap, held at its rim).
  Gel(int cx, int cy, int cz, bool direct_start = true, bool skin = false, const SimConfig& sim_config = {},
      const InsertionConfig& insertion = {}) {
    MeshConfig mc;
    mc.cells_x = cx;
    mc.cells_y = cy;
    mc.cells_z = cz;
    TetMesh mesh = make_box_mesh(mc);
    std::vector<TissueBody> bodies(1);
    bodies[0].fixed_nodes = mesh.nodes_with_tag("y-");
    bodies[0].mesh = std::move(mesh);
    if (skin) {
      MeshConfig sc = mc;
      sc.size.x() = 0.01;
      sc.origin.x() = -0.015;
      sc.cells_x = 2;
      TissueBody b;
      b.mesh = make_box_mesh(sc);
      for (const char* f : {"y-", "y+", "z-", "z+"})
        for (int id : b.mesh.nodes_with_tag(f)) b.fixed_nodes.push_back(id);
      b.material.young_modulus = 20e3;
      b.material.poisson_ratio = 0.3;
      bodies.push_back(std::move(b));
      tip_x = -0.016;
    }
    auto tissue = std::make_shared<const TissueModel>(std::move(bodies));
    auto needle = std::make_shared<const BeamModel>(NeedleConfig{});
    model = SimModel::create(tissue, needle, sim_config, insertion, "x-");
    sim = std::make_unique<Simulator>(model);
    sim->set_direct_start(direct_start);
    state = sim->initial_state(base());
  }
  Pose base() const { return {Vec3(tip_x - model->needle().length(), 0.0, 0.0), Mat3::Identity()}; }
  void advance(double dx) {
    tip_x += dx;
    last = sim->step(state, base());
  }
  void insert_to(double depth, double speed) {
    const double dx = speed * model->sim().dt;
    while (state.depth < depth) advance(dx);
  }
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// Tissue solver work per step, summed over the timed steps.
struct SolverWork {
  int steps = 0, refactorizations = 0, pcg_iterations = 0, compliance_points = 0;
  void add(const StepReport& r) {
    ++steps;
    refactorizations += r.refactorized;
    pcg_iterations += r.pcg_iterations;
    compliance_points += r.compliance_points;
  }
  void report(benchmark::State& st) const {
    if (steps == 0) return;
    st.counters["pcg_it"] = static_cast<double>(pcg_iterations) / steps;
    st.counters["cols_per_step"] = 3.0 * compliance_points / steps;
    st.counters["refactor_per_100"] = 100.0 * refactorizations / steps;
  }
};

void report(benchmark::State& st, const Gel& g, std::vector<double>& mm, std::vector<double>& fe,
            std::vector<double>& fact, std::vector<double>& pgs) {
  if (mm.empty()) return;
  std::vector<double> total(mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) total[i] = mm[i] + fe[i];
  st.counters["tets"] = g.model->tissue().num_tets();
  st.counters["rows"] = g.last.n_constraints;
  st.counters["depth_mm"] = 1e3 * g.state.depth;
  st.counters["MM_ms"] = median(mm);
  st.counters["FE_ms"] = median(fe);
  st.counters["step_ms"] = median(total);
  // The tail: a refactorization made in its step costs the whole factorization there.
  std::sort(total.begin(), total.end());
  st.counters["p99_ms"] = total[static_cast<std::size_t>(std::ceil(0.99 * total.size())) - 1];
  st.counters["max_ms"] = total.back();
  if (!fact.empty()) st.counters["factor_ms"] = median(fact);
  if (!pgs.empty()) st.counters["pgs_it"] = median(pgs);
}

/// One numeric factorization of the tissue system at the current state (same backend as the step).
double time_factorization(const Gel& g) {
  TissueSolverOptions o;
  o.backend = g.model->sim().linear_solver;
  TissueSystem sys(g.model->tissue_ptr(), o, g.model->sim().dt);
  TissueState t = g.state.tissue;
  sys.assemble(t, Vec3::Zero());
  SparseSolver solver(sparse_backend_from_name(o.backend, g.model->tissue().num_free_dofs()));
  solver.analyze(sys.system_matrix());
  Stopwatch sw;
  solver.factorize(sys.system_matrix());
  return sw.elapsed_ms();
}

// The timed part of the rows: steps at 2 mm/s (the paper's insertion speed), the factorization
// alone timed (outside the manual time) on the first `factorizations` of them.
void time_insertion_steps(benchmark::State& st, Gel& g, std::size_t factorizations) {
  std::vector<double> mm, fe, fact, pgs;
  SolverWork work;
  for (auto _ : st) {
    g.advance(2e-3 * g.model->sim().dt);
    mm.push_back(g.last.mm_ms);
    fe.push_back(g.last.fe_ms);
    pgs.push_back(g.last.solver_iterations);
    work.add(g.last);
    st.SetIterationTime(1e-3 * (g.last.mm_ms + g.last.fe_ms));
    if (fact.size() < factorizations) fact.push_back(time_factorization(g));
  }
  report(st, g, mm, fe, fact, pgs);
  work.report(st);
}

// Table II: 10 cm inserted, then steps at 2 mm/s (the paper's insertion speed).
// Arg 1: the default constraint solver; arg 0: PGS sweeps only (no active-set direct stage: the
// solver before it, for the before/after comparison in one run).
void BM_Table2Step(benchmark::State& st) {
  Gel g(10, 4, 4, st.range(0) != 0);
  g.insert_to(0.09, 0.02);  // setup: fast insertion to 9 cm; the 500 timed steps reach 10 cm
  time_insertion_steps(st, g, 20);
}
BENCHMARK(BM_Table2Step)->Arg(0)->Arg(1)->UseManualTime()->Iterations(500)->Unit(benchmark::kMillisecond);

// Table II on the gel studies' coupling before issue 28 (arg 0: Coulomb mu 0.3 with a 100 N/mm lateral
// spring at points every 10 mm) and today's (arg 1: rigid lateral rows, points at least one element
// apart, the InsertionConfig defaults), in one run.
void BM_Table2Coupling(benchmark::State& st) {
  InsertionConfig ins;
  if (st.range(0) == 0) {
    ins.shaft_lateral_stiffness = 1e5;
    ins.spacing_elements = 0.0;
  }
  Gel g(10, 4, 4, true, false, {}, ins);
  g.insert_to(0.09, 0.02);
  time_insertion_steps(st, g, 0);
}
BENCHMARK(BM_Table2Coupling)->Arg(0)->Arg(1)->UseManualTime()->Iterations(500)->Unit(benchmark::kMillisecond);

// Table II with a skin in front of the gel (arg 1) against without (arg 0): 9 to 10 cm from the
// first entry point, so with the skin 8.5 cm of it in the gel and one point more in the skin.
void BM_Table2Skin(benchmark::State& st) {
  Gel g(10, 4, 4, true, st.range(0) != 0);
  g.insert_to(0.09, 0.02);
  time_insertion_steps(st, g, 20);
}
BENCHMARK(BM_Table2Skin)->Arg(0)->Arg(1)->UseManualTime()->Iterations(500)->Unit(benchmark::kMillisecond);

// Scaling with mesh size: 1 cm inserted (fast), then a few timed steps.
void BM_StepVsMeshSize(benchmark::State& st) {
  const int scale = static_cast<int>(st.range(0));  // cells multiplier
  static const int cells[][3] = {{10, 4, 4}, {16, 6, 6}, {24, 10, 10}, {40, 16, 16}};
  SimConfig sc;
  if (st.range(1) > 0) sc.pcg_tolerance = std::pow(10.0, -static_cast<double>(st.range(1)));
  if (st.range(2) > 0) sc.refactor_every = static_cast<int>(st.range(2));
  if (st.range(3) > 0) sc.free_motion = st.range(3) == 1 ? FreeMotion::kPcg : FreeMotion::kFactorized;
  if (st.range(4) > 0) sc.background_refactor = BackgroundRefactor::kOff;
  Gel g(cells[scale][0], cells[scale][1], cells[scale][2], true, false, sc);
  g.insert_to(0.01, 0.05);
  time_insertion_steps(st, g, 1);  // one factorization: the large meshes take seconds each
}
// Arg 3: simulation.free_motion 0 auto (today's default), 1 pcg (the scheme before issue 15 at
// every size); arg 4: simulation.background_refactor 0 auto (the default: on from 2000 free
// nodes), 1 off (before issue 32). Before / after in one run; the large meshes run 200 and 100
// steps, so that refactorizations (every 50 steps or 0.05 rad) are in the mean and the tail.
BENCHMARK(BM_StepVsMeshSize)
    ->UseManualTime()
    ->Args({0, 0, 0, 1, 0})
    ->Args({0, 0, 0, 0, 0})
    ->Args({1, 0, 0, 1, 0})
    ->Args({1, 0, 0, 0, 0})
    ->Args({1, 0, 0, 2, 0})
    ->Iterations(60)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepVsMeshSize)
    ->UseManualTime()
    ->Args({2, 0, 0, 1, 0})
    ->Args({2, 0, 0, 0, 1})
    ->Args({2, 0, 0, 0, 0})
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepVsMeshSize)
    ->UseManualTime()
    ->Args({3, 0, 0, 1, 0})
    ->Args({3, 0, 0, 0, 1})
    ->Args({3, 0, 0, 0, 0})
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace needlesteer::study

BENCHMARK_MAIN();
