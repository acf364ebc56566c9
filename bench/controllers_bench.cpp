// Table II with the controllers (issue 5): studies/gel_straight.yaml's trial 0 run by each
// inverse controller to 8.5 cm depth (setup), then 300 timed steps (to about 9.7 cm); and the
// liver (issue 12): studies/liver_respiration.yaml's trial 0 (abdominal wall, breathing liver,
// UR3e) to 5 cm from the skin, then 300 timed steps (to about 6 cm):
// per-step medians of MM (matrices), Inv (the controller: 12 perturbed finishes and the
// least squares for iso-constraint, one constraint-space solve for obj-constraint, the network's
// forward pass for fcn) and FE
// (free motion, constraints, correction), as the trial records them. Run it on one core:
//
//   taskset -c 0 build/release/bench/controllers_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <array>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "control/insertion_trial.hpp"
#include "core/error.hpp"
#include "study/study.hpp"

#ifndef NS_SOURCE_DIR
#define NS_SOURCE_DIR "."
#endif

namespace needlesteer {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// `cells`: the gel box's cells (x, y, z) instead of the study's (0: the study's mesh).
void controller_step(benchmark::State& st, const std::string& study_file, const std::string& variant,
                     double setup_depth, int trial = 0, std::array<int, 3> cells = {0, 0, 0}) {
  const Study study = load_study(std::string(NS_SOURCE_DIR) + "/studies/" + study_file);
  const VariantSpec* spec = nullptr;
  for (const VariantSpec& v : study.variants)
    if (v.name == variant) spec = &v;
  if (!spec) {
    st.SkipWithError(("variant not in studies/" + study_file).c_str());
    return;
  }
  TrialConfig config = spec->config;
  if (cells[0] > 0) {
    config.tissue.mesh.cells_x = cells[0];
    config.tissue.mesh.cells_y = cells[1];
    config.tissue.mesh.cells_z = cells[2];
  }
  std::unique_ptr<InsertionModel> made;
  try {
    made = std::make_unique<InsertionModel>(config, std::string(NS_SOURCE_DIR) + "/studies");
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());  // e.g. a model file not trained yet
    return;
  }
  const InsertionModel& model = *made;
  InsertionRun run(model, trial, trial_seed(study.seed, trial));
  try {
    while (run.depth() < setup_depth && !run.finished()) run.step();  // setup: not timed
  } catch (const NumericalError& e) {
    st.SkipWithError((std::string("the trial diverged in the set-up: ") + e.what()).c_str());
    return;
  }
  std::vector<double> mm, inv, fe, total;
  StepSample last;
  for (auto _ : st) {
    if (run.finished()) {
      st.SkipWithError("the trial ended before the timed steps");
      break;
    }
    try {
      last = run.step();
    } catch (const NumericalError& e) {
      st.SkipWithError((std::string("the trial diverged: ") + e.what()).c_str());
      break;
    }
    mm.push_back(last.mm_ms);
    inv.push_back(last.inv_ms);
    fe.push_back(last.fe_ms);
    total.push_back(last.mm_ms + last.inv_ms + last.fe_ms);
    st.SetIterationTime(1e-3 * total.back());
  }
  if (total.empty()) return;
  st.counters["depth_mm"] = 1e3 * run.depth();
  st.counters["tets"] = model.scene().mesh().num_tets();
  st.counters["rows"] = last.n_constraints;
  st.counters["MM_ms"] = median(mm);
  st.counters["Inv_ms"] = median(inv);
  st.counters["FE_ms"] = median(fe);
  st.counters["total_ms"] = median(total);
}
void BM_ControllerStep(benchmark::State& st, const std::string& variant) {
  controller_step(st, "gel_straight.yaml", variant, 0.085);
}
// The 14.4k-tet gel (24 x 10 x 10 cells, issue 15): the controllers' work on top of the step,
// gel_straight trial 0 from 5 cm (simulation.free_motion auto: factorized at this size).
void BM_ControllerStep14k(benchmark::State& st, const std::string& variant) {
  controller_step(st, "gel_straight.yaml", variant, 0.05, 0, {24, 10, 10});
}
BENCHMARK_CAPTURE(BM_ControllerStep14k, iso_constraint, std::string("iso-constraint"))
    ->UseManualTime()->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ControllerStep14k, obj_constraint, std::string("obj-constraint"))
    ->UseManualTime()->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ControllerStep14k, open_loop, std::string("open-loop"))
    ->UseManualTime()->Iterations(100)->Unit(benchmark::kMillisecond);

// The liver rows: liver_respiration's trial 0 from 5 cm, the same for every controller.
void BM_LiverStep(benchmark::State& st, const std::string& variant) {
  controller_step(st, "liver_respiration.yaml", variant, 0.05);
}
BENCHMARK_CAPTURE(BM_ControllerStep, iso_constraint, std::string("iso-constraint"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ControllerStep, obj_constraint, std::string("obj-constraint"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);
// The paper's MLP row: the shipped FCN (models/gel_fcn.nsmodel); Inv is its forward pass.
BENCHMARK_CAPTURE(BM_ControllerStep, fcn, std::string("fcn"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);
// The liver rows: the shipped RFCN (models/liver_rfcn.nsmodel) against the inverse-FE controllers.
BENCHMARK_CAPTURE(BM_LiverStep, rfcn, std::string("rfcn"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LiverStep, iso_constraint, std::string("iso-constraint"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LiverStep, obj_constraint, std::string("obj-constraint"))
    ->UseManualTime()->Iterations(300)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace needlesteer

BENCHMARK_MAIN();
