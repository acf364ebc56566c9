#include "study/verification_convergence.hpp"
#include "core/layers.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "control/insertion_trial.hpp"
#include "needlesteer/convergence_study_text.hpp"
#include "study/runner_math_threads.hpp"

namespace needlesteer::study {
namespace {

// The finest mesh's values, recorded on 2026-12-25 (commit 736a37f) by `needlesteer study
// studies/convergence_gel.yaml` and `needlesteer verify --only convergence` (the same runs) on
// AMD EPYC (docs/results/2026-12-25-convergence-force-window.md, its 25920-tet rows).
struct Recorded {
  const char* controller;
  double tip_y_10cm_mm;  // lateral tip position at 10 cm depth (mm)
  double force_n[2];     // mean |base force| over the 5 s before 5 and 10 cm (N)
};
constexpr Recorded kRecorded[] = {
    {"open-loop", 6.976974, {0.3618990, 0.4243921}},
    {"iso-constraint", 7.362294, {0.3787848, 0.4501854}},
};
// Relative tolerances of the recorded rows: well above what round-off could move (a trial is
// deterministic; another compiler or BLAS may move the last digits, a flipped stick/slip decision
// more), under 1% so that a 1% change of a reference fails.
constexpr double kRecordedTipTolerance = 0.003;
constexpr double kRecordedForceTolerance = 0.005;
// The bounds on the two finest meshes. iso-constraint's closed loop moves with round-off
// by more than that: the same needle matrix factorized another way moved gel_straight's 200 iso
// trials by up to 0.25 mm (docs/results/2026-12-21-gel-studies.md#gel_straight), so its lateral
// bound is that floor (docs/results/2026-12-22-mesh-convergence.md).
constexpr double kTipBoundMm = 0.1;
constexpr double kIsoTipBoundMm = 0.25;
constexpr double kForceBound = 0.05;

const char* depth_label(int k) { return k == 0 ? "5 cm" : "10 cm"; }

}  // namespace

double box_element_size(const TrialConfig& config) {
  const MeshConfig& mesh = config.tissue.mesh;
  if (mesh.source != "box") return kNaN;
  const double tets = 6.0 * mesh.cells_x * mesh.cells_y * mesh.cells_z;
  const double volume = mesh.size.x() * mesh.size.y() * mesh.size.z() / tets;
  return std::cbrt(6.0 * std::sqrt(2.0) * volume);
}

Study convergence_study() { return load_study_text(kConvergenceStudyYaml, kConvergenceStudyName); }

std::vector<ConvergenceRun> run_convergence(const Study& study) {
  pin_math_library_threads();
  const std::size_t n = study.variants.size();
  std::vector<ConvergenceRun> runs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const VariantSpec& v = study.variants[i];
    const MeshConfig& mesh = v.config.tissue.mesh;
    runs[i].variant = v.name;
    runs[i].controller = v.controller;
    runs[i].tets = mesh.source == "box" ? 6 * mesh.cells_x * mesh.cells_y * mesh.cells_z : 0;
    runs[i].element_size = box_element_size(v.config);
  }
  // The finest meshes first: the longest runs start at once, the short ones fill in.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return runs[a].tets > runs[b].tets; });
  const std::uint64_t seed = trial_seed(study.seed, 0);
  const std::string base_dir = std::filesystem::path(study.source_path).parent_path().string();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          pin_math_threads_in_this_thread();
          ConvergenceRun& run = runs[order[k]];
          const StopFlag stop{false};
          const TrialResult result =
              control::make_trial_program(study.variants[order[k]].config, base_dir)->run(0, seed, stop);
          run.status = std::string(to_string(result.status));
          run.wall_s = result.wall_s;
          for (int d = 0; d < 2; ++d) run.at[d] = measure_at_depth(result.steps, kConvergenceDepths[d]);
          if (!result.steps.empty()) run.tip_end = result.steps.back().tip;
        }
      },
      tbb::simple_partitioner());
  return runs;
}

VerificationTable rows_from(const std::vector<ConvergenceRun>& runs) {
  VerificationTable rows;
  std::vector<std::string> controllers;
  for (const auto& r : runs)
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
  for (const auto& c : controllers) {
    std::vector<const ConvergenceRun*> mine;
    for (const auto& r : runs)
      if (r.controller == c) mine.push_back(&r);
    std::stable_sort(mine.begin(), mine.end(),
                     [](const ConvergenceRun* a, const ConvergenceRun* b) { return a->tets > b->tets; });
    const std::string who = "convergence: " + c + ", ";
    if (mine.size() < 2) {
      rows.push_back({who + "fewer than two meshes", 0.0, kNaN, 0.0});
      continue;
    }
    const ConvergenceRun& f = *mine[0];  // finest
    const ConvergenceRun& s = *mine[1];  // second finest
    const bool done = f.status == "done" && s.status == "done";
    const auto value = [&](double v) { return done ? v : kNaN; };
    const std::string meshes = std::to_string(f.tets) + " vs " + std::to_string(s.tets) + " tets, ";
    // a. The lateral tip position at 10 cm depth, the two finest apart (mm).
    const Vec3 df = f.at[1].tip - s.at[1].tip;
    const double tip_bound = c == "iso-constraint" ? kIsoTipBoundMm : kTipBoundMm;
    rows.push_back(
        {who + "tip (y,z) at 10 cm, " + meshes + "mm apart", 0.0, value(1e3 * std::hypot(df.y(), df.z())), tip_bound});
    // b. The base force at 5 and 10 cm, the two finest's relative difference.
    for (int d = 0; d < 2; ++d)
      rows.push_back({who + "base force at " + depth_label(d) + ", " + meshes + "|dF|/F", 0.0,
                      value(std::abs(f.at[d].force - s.at[d].force) / f.at[d].force), kForceBound});
    // c. The finest mesh against its recorded values.
    const auto rec =
        std::find_if(std::begin(kRecorded), std::end(kRecorded), [&](const Recorded& x) { return c == x.controller; });
    if (rec == std::end(kRecorded)) {
      rows.push_back({who + "no recorded values for this controller", 0.0, kNaN, 0.0});
      continue;
    }
    const std::string finest = who + std::to_string(f.tets) + " tets, ";
    const auto finest_value = [&](double v) { return f.status == "done" ? v : kNaN; };
    rows.push_back({finest + "tip y at 10 cm (mm), recorded", rec->tip_y_10cm_mm, finest_value(1e3 * f.at[1].tip.y()),
                    kRecordedTipTolerance});
    for (int d = 0; d < 2; ++d)
      rows.push_back({finest + "base force at " + depth_label(d) + " (N), recorded", rec->force_n[d],
                      finest_value(f.at[d].force), kRecordedForceTolerance});
  }
  return rows;
}

VerificationTable verify_convergence() { return rows_from(run_convergence(convergence_study())); }

}  // namespace needlesteer::study
