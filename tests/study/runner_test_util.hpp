#pragma once
#include "test_namespaces.hpp"
// Test doubles for the runner tests: a deterministic trial program and a synthetic study.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "store/results_db.hpp"
#include "study/runner.hpp"
#include "study/study.hpp"

namespace needlesteer::testing {

/// A fresh directory under the temp dir, removed with the object.
class RunnerScratch {
 public:
  explicit RunnerScratch(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("needlesteer_runner_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~RunnerScratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A study of `trials` trials and `variants` variants ("v0", "v1", ...), without a YAML file.
inline Study double_study(int trials, int variants, std::uint64_t seed = 42, const std::string& hash = "hash-a") {
  Study s;
  s.name = "double";
  s.source_path = "tests/double.yaml";
  s.yaml_text = "study: {name: double}\n";
  s.resolved_yaml = "study: {name: double, seed: " + std::to_string(seed) + "}\n";
  s.content_hash = hash;
  s.seed = seed;
  s.trials = trials;
  for (int v = 0; v < variants; ++v) {
    VariantSpec spec;
    spec.name = "v" + std::to_string(v);
    spec.controller = "open-loop";
    spec.overrides_yaml = "{}";
    spec.resolved_yaml = "variant: " + spec.name + "\n";
    s.variants.push_back(spec);
  }
  return s;
}

/// What a double does at one step of one trial (signals, kills, waits): tests plug it in.
using StepHook = std::function<void(int variant, int trial_index, int step)>;

/// A deterministic trial: its numbers depend only on (variant, trial index, seed). Timing
/// columns get wall-clock values, which the determinism comparison must exclude.
class DoubleProgram : public TrialProgram {
 public:
  DoubleProgram(int variant, std::atomic<int>* calls, StepHook hook = {}, double step_sleep_s = 0.0)
      : variant_(variant), calls_(calls), hook_(std::move(hook)), sleep_s_(step_sleep_s) {}

  TrialResult run(int trial_index, std::uint64_t seed, const StopFlag& stop) const override {
    if (calls_) calls_->fetch_add(1);
    Rng rng(seed ^ (0x9E37ULL * static_cast<std::uint64_t>(variant_ + 1)));
    TrialResult r;
    r.target = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
    const int n = 5 + trial_index % 4;
    if (trial_index % 7 == 5) throw NumericalError("double: inverted element at step 2");
    for (int i = 0; i < n; ++i) {
      if (hook_) hook_(variant_, trial_index, i);
      if (stop.load()) {
        r.status = TrialStatus::kInterrupted;
        r.reason = "interrupted by a signal";
        r.n_steps = i;
        return r;
      }
      if (sleep_s_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s_));
      Stopwatch clock;
      StepSample s;
      s.step = i;
      s.t = 0.02 * i;
      s.tip = Vec3(rng.normal(), rng.normal(), rng.normal()) * 1e-3;
      s.target = r.target;
      s.tip_error = s.tip.norm();
      s.theta1 = rng.uniform();
      s.theta2 = rng.uniform();
      s.rcm_error = 1e-4 * rng.uniform();
      s.depth = 1e-3 * i;
      s.delta_x.setConstant(rng.normal());
      s.n_constraints = i;
      s.solver_iterations = static_cast<int>(rng.next_u64() % 20);
      s.mm_ms = clock.elapsed_ms() +
                1e-6 * static_cast<double>(std::chrono::steady_clock::now().time_since_epoch().count() % 1000);
      s.fe_ms = s.mm_ms * 2;
      r.steps.push_back(s);
    }
    r.n_steps = n;
    r.status = TrialStatus::kDone;
    return r;
  }

 private:
  int variant_;
  std::atomic<int>* calls_;
  StepHook hook_;
  double sleep_s_;
};

inline std::vector<std::unique_ptr<TrialProgram>> double_programs(const Study& s, std::atomic<int>* calls,
                                                                  StepHook hook = {}, double sleep_s = 0.0) {
  int v = 0;
  return build_programs(s,
                        [&](const VariantSpec&) { return std::make_unique<DoubleProgram>(v++, calls, hook, sleep_s); });
}

/// Every stored value except ids and wall-clock/timing columns, keyed by (variant idx, trial
/// index, step): equal dumps mean equal stored metrics.
inline std::string dump_metrics(const std::filesystem::path& db_path) {
  ResultsDb rdb(db_path, ResultsDb::Open::kExisting);
  Database& db = rdb.db();
  const auto cols = [&](const char* table, const std::set<std::string>& skip, const char* prefix) {
    Statement st(db, std::string("SELECT name FROM pragma_table_info('") + table + "') ORDER BY cid");
    std::string out;
    while (st.step()) {
      const std::string c = st.column_text(0);
      if (skip.count(c)) continue;
      out += std::string(out.empty() ? "" : " || '|' || ") + "quote(" + prefix + c + ")";
    }
    return out;
  };
  const std::string trial_cols =
      cols("trial",
           {"id", "variant_id", "wall_s", "finished_at", "end_mm_ms", "end_inv_ms", "end_fe_ms", "mean_step_ms"}, "t.");
  const std::string step_cols = cols("step", {"trial_id", "mm_ms", "inv_ms", "fe_ms"}, "s.");
  std::string out;
  Statement t(db, "SELECT v.idx, v.name, " + trial_cols + ", (SELECT group_concat(" + step_cols +
                      ", char(10)) FROM (SELECT * FROM step WHERE trial_id = t.id ORDER BY step) s)"
                      " FROM trial t JOIN variant v ON t.variant_id = v.id ORDER BY v.idx, t.trial_index");
  while (t.step())
    out += t.column_text(0) + " " + t.column_text(1) + " " + t.column_text(2) + "\n" + t.column_text(3) + "\n";
  return out;
}

}  // namespace needlesteer::testing
