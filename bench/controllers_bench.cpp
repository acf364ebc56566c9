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
#include <chrono>

#include <algorithm>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "control/insertion_trial.hpp"
#include "core/error.hpp"
#include "study/study.hpp"

#ifndef NS_SOURCE_DIR
#define NS_SOURCE_DIR "."
#endif

namespace needlesteer::study {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// A study's variant, built and run to `setup_depth` (untimed): the trial the benchmarks time.
struct PreparedTrial {
  std::unique_ptr<InsertionModel> model;
  std::unique_ptr<InsertionRun> run;
};

/// `cells`: the gel box's cells (x, y, z) instead of the study's (0: the study's mesh). On
/// failure, the benchmark is skipped with the reason and the result holds no run.
PreparedTrial prepare_trial(benchmark::State& st, const std::string& study_file, const std::string& variant,
                            double setup_depth, int trial = 0, std::array<int, 3> cells = {0, 0, 0}) {
  PreparedTrial out;
  const Study study = load_study(std::string(NS_SOURCE_DIR) + "/studies/" + study_file);
  const VariantSpec* spec = nullptr;
  for (const VariantSpec& v : study.variants)
    if (v.name == variant) spec = &v;
  if (!spec) {
    st.SkipWithError(("variant " + variant + " not in studies/" + study_file).c_str());
    return out;
  }
  TrialConfig config = spec->config;
  if (cells[0] > 0) {
    config.tissue.mesh.cells_x = cells[0];
    config.tissue.mesh.cells_y = cells[1];
    config.tissue.mesh.cells_z = cells[2];
  }
  try {
    out.model = std::make_unique<InsertionModel>(config, std::string(NS_SOURCE_DIR) + "/studies");
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());  // e.g. a model file not trained yet
    return out;
  }
  auto run = std::make_unique<InsertionRun>(*out.model, trial, trial_seed(study.seed, trial));
  try {
    while (run->depth() < setup_depth && !run->finished()) run->step();  // setup: not timed
  } catch (const NumericalError& e) {
    st.SkipWithError((std::string("the trial diverged in the set-up: ") + e.what()).c_str());
    return out;
  }
  out.run = std::move(run);
  return out;
}

void controller_step(benchmark::State& st, const std::string& study_file, const std::string& variant,
                     double setup_depth, int trial = 0, std::array<int, 3> cells = {0, 0, 0}) {
  PreparedTrial prepared = prepare_trial(st, study_file, variant, setup_depth, trial, cells);
  if (!prepared.run) return;
  const InsertionModel& model = *prepared.model;
  InsertionRun& run = *prepared.run;
  std::vector<double> mm, inv, fe, total;
  double pcg = 0.0;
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
    pcg += last.pcg_iterations;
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
  st.counters["pcg"] = pcg / static_cast<double>(total.size());  // mean per step
}
// Registers `fn` for each of `variants` as "<name>/<variant, '-' as '_'>" (BENCHMARK_CAPTURE's
// names), timed by the steps' recorded times in ms over `iterations` steps.
bool register_variants(const char* name, void (*fn)(benchmark::State&, const std::string&), int iterations,
                       std::initializer_list<const char*> variants) {
  for (const char* v : variants) {
    std::string case_name = v;
    std::replace(case_name.begin(), case_name.end(), '-', '_');
    benchmark::RegisterBenchmark((std::string(name) + "/" + case_name).c_str(), fn, std::string(v))
        ->UseManualTime()
        ->Iterations(iterations)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}

void BM_ControllerStep(benchmark::State& st, const std::string& variant) {
  controller_step(st, "gel_straight.yaml", variant, 0.085);
}
// The whole step of controller a against controller b's, side by side in one run (issue 11:
// "the whole fcn step faster than obj-constraint's"; the 0.01 ms the fcn saves in Inv is below
// the MM and FE drift between separate runs). gel_straight's trial 0 runs to 8.5 cm under each,
// then blocks of 10 steps are taken in turn, a b, b a, a b, ..., so both trials see the same
// machine; a block is long enough for each trial's data to be in cache, as in a study, where a
// thread runs one trial at a time. One iteration = one pair of blocks (30 pairs: 300 steps each).
// Counters: each one's median step (wall time of InsertionRun::step(), which also builds T and
// the record; and the recorded MM + Inv + FE, Inv alone), the median over the pairs of the ratio
// of the block times a/b, the share of pairs in which a's block was the faster, and each one's
// mean PCG iterations per step of the tissue's free motion (work that follows the trajectory).
void BM_StepPaired(benchmark::State& st, const std::string& a, const std::string& b) {
  constexpr int kBlock = 10;
  PreparedTrial ta = prepare_trial(st, "gel_straight.yaml", a, 0.085);
  if (!ta.run) return;
  PreparedTrial tb = prepare_trial(st, "gel_straight.yaml", b, 0.085);
  if (!tb.run) return;
  struct Times {
    std::vector<double> wall, phases, inv;
    double pcg = 0.0;  // the tissue free motion's PCG iterations, summed
  } times_a, times_b;
  // One block of steps of `run`; its wall time (ms), or a negative value after a skip.
  auto block = [&](InsertionRun& run, Times& times) {
    double sum = 0.0;
    for (int k = 0; k < kBlock; ++k) {
      if (run.finished()) {
        st.SkipWithError("a trial ended before the timed steps");
        return -1.0;
      }
      StepSample s;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        s = run.step();
      } catch (const NumericalError& e) {
        st.SkipWithError((std::string("a trial diverged: ") + e.what()).c_str());
        return -1.0;
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      times.wall.push_back(ms);
      times.phases.push_back(s.mm_ms + s.inv_ms + s.fe_ms);
      times.inv.push_back(s.inv_ms);
      times.pcg += s.pcg_iterations;
      sum += ms;
    }
    return sum;
  };
  std::vector<double> ratio;
  int a_faster = 0, pair = 0;
  for (auto _ : st) {
    double ms_a = 0.0, ms_b = 0.0;
    if (pair % 2 == 0) {
      ms_a = block(*ta.run, times_a);
      ms_b = ms_a < 0.0 ? -1.0 : block(*tb.run, times_b);
    } else {
      ms_b = block(*tb.run, times_b);
      ms_a = ms_b < 0.0 ? -1.0 : block(*ta.run, times_a);
    }
    if (ms_a < 0.0 || ms_b < 0.0) break;
    ratio.push_back(ms_a / ms_b);
    if (ms_a < ms_b) ++a_faster;
    ++pair;
    st.SetIterationTime(1e-3 * (ms_a + ms_b));
  }
  if (ratio.empty()) return;
  st.SetLabel(a + " (a) vs " + b + " (b)");
  st.counters["step_a_ms"] = median(times_a.wall);
  st.counters["step_b_ms"] = median(times_b.wall);
  st.counters["phases_a_ms"] = median(times_a.phases);
  st.counters["phases_b_ms"] = median(times_b.phases);
  st.counters["Inv_a_ms"] = median(times_a.inv);
  st.counters["Inv_b_ms"] = median(times_b.inv);
  st.counters["pcg_a"] = times_a.pcg / static_cast<double>(times_a.wall.size());
  st.counters["pcg_b"] = times_b.pcg / static_cast<double>(times_b.wall.size());
  st.counters["ratio_a_b"] = median(ratio);
  st.counters["a_faster"] = static_cast<double>(a_faster) / static_cast<double>(ratio.size());
}
BENCHMARK_CAPTURE(BM_StepPaired, fcn_vs_obj, std::string("fcn"), std::string("obj-constraint"))
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond);
// a and b swapped: a bias of the pairing itself (which trial was built first, where its data
// lies) multiplies both ratios alike, so sqrt(ratio(fcn, obj) / ratio(obj, fcn)) is free of it.
BENCHMARK_CAPTURE(BM_StepPaired, obj_vs_fcn, std::string("obj-constraint"), std::string("fcn"))
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond);
// Two identical trials: what the pairing resolves (the ratio of the same work).
BENCHMARK_CAPTURE(BM_StepPaired, obj_vs_obj, std::string("obj-constraint"), std::string("obj-constraint"))
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond);

// The 14.4k-tet gel (24 x 10 x 10 cells, issue 15): the controllers' work on top of the step,
// gel_straight trial 0 from 5 cm (simulation.free_motion auto: factorized at this size).
void BM_ControllerStep14k(benchmark::State& st, const std::string& variant) {
  controller_step(st, "gel_straight.yaml", variant, 0.05, 0, {24, 10, 10});
}
[[maybe_unused]] const bool kStep14kRegistered = register_variants("BM_ControllerStep14k", BM_ControllerStep14k, 100,
                                                                   {"iso-constraint", "obj-constraint", "open-loop"});

// The liver rows: liver_respiration's trial 0 from 5 cm, the same for every controller.
void BM_LiverStep(benchmark::State& st, const std::string& variant) {
  controller_step(st, "liver_respiration.yaml", variant, 0.05);
}
// fcn: the paper's MLP row, the shipped FCN (models/gel_fcn.nsmodel); Inv is its forward pass.
[[maybe_unused]] const bool kStepRegistered =
    register_variants("BM_ControllerStep", BM_ControllerStep, 300, {"iso-constraint", "obj-constraint", "fcn"});
// The liver rows: the shipped RFCN (models/liver_rfcn.nsmodel) against the inverse-FE controllers.
[[maybe_unused]] const bool kLiverRegistered =
    register_variants("BM_LiverStep", BM_LiverStep, 300, {"rfcn", "iso-constraint", "obj-constraint"});

}  // namespace
}  // namespace needlesteer::study

BENCHMARK_MAIN();
