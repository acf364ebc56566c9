#pragma once
#include "core/layers.hpp"
// Mesh convergence of the gel insertion as `needlesteer verify --only convergence` (issue 28;
// docs/verification.md#mesh-convergence, numbers: docs/results/2026-12-22-mesh-convergence.md).
// Runs trial 0 of every variant of studies/convergence_gel.yaml, compiled into the program
// (needlesteer/convergence_study_text.hpp): one insertion, open-loop and iso-constraint, on five
// meshes of one gel box; the same trials `needlesteer study studies/convergence_gel.yaml` stores.
// Per run: the tip when the depth first reaches 5 and 10 cm, the base force there (the mean |F|
// over the 5 s ending at that step, the last 10 mm of insertion: iso-constraint's stick/slip
// decisions flip from step to step), the tip at the end. Rows per controller (the two finest
// meshes against each other, and the finest against the values recorded on the results page):
//   tip (y, z) at 10 cm, finest two apart (mm)                 reference 0, absolute 0.1 mm
//   base force at 5 and 10 cm, finest two |F1 - F2| / F_finest reference 0, absolute 0.05
//   finest mesh: tip y at 10 cm (mm), base force at 5 and 10 cm (N) against recorded values,
//   relative 0.3% (y) and 0.5% (force): a 1% change of a reference fails them.
// The tip's axial position does not converge (it grows like 1/h: the cutting force is one point
// load on the tissue mesh), so it has no row; the figure (report/fig_convergence.hpp) shows it.
// Minutes: ten insertions, the finest on 25920 tets (97 s on 2 cores, 159 s of CPU).
#include <string>
#include <vector>

#include "core/depth_measurement.hpp"
#include "core/pose.hpp"
#include "core/trial.hpp"
#include "core/verification.hpp"
#include "study/study.hpp"

namespace needlesteer::study {

/// The depths measured (m); the measurement: core/depth_measurement.hpp.
inline constexpr double kConvergenceDepths[2] = {0.05, 0.10};

/// One run of the convergence study (SI units).
struct ConvergenceRun {
  std::string variant;                  // "open-loop-960"
  std::string controller;               // controller.kind
  int tets = 0;                         // box cells x 6
  double element_size = kNaN;           // m: the edge of the regular tet of an element's volume (box / tets)
  std::string status;                   // the trial's status (done, failed, diverged, ...)
  DepthMeasurement at[2];               // at kConvergenceDepths
  Vec3 tip_end = Vec3::Constant(kNaN);  // world (m), the last step
  double wall_s = kNaN;
};

/// The box mesh's element size (m): cbrt(6 sqrt(2) V) of the mean tet volume V = box / (6 cells),
/// as SimModel::element_size computes it per tet. NaN when the tissue is not a generated box.
double box_element_size(const TrialConfig& config);

/// The compiled-in studies/convergence_gel.yaml, loaded (load_study_text).
Study convergence_study();
/// Runs trial 0 of every variant of `study` (tbb::parallel_for over variants, the finest
/// first; BLAS single-threaded in each), results in variant order: deterministic.
std::vector<ConvergenceRun> run_convergence(const Study& study);
/// The verify rows of `runs` (pure): per controller in first-appearance order, the two finest
/// meshes (by tets) compared, the finest against the recorded references. A row whose runs are
/// missing, not done or never reached its depth computes NaN and fails.
VerificationTable rows_from(const std::vector<ConvergenceRun>& runs);
/// rows_from(run_convergence(convergence_study())).
VerificationTable verify_convergence();

}  // namespace needlesteer::study
