#pragma once
#include "core/layers.hpp"
// The mesh-convergence figure (issue 28; studies/convergence_gel.yaml,
// docs/results/2026-12-22-mesh-convergence.md): per controller, trial 0 on several meshes of one
// gel box, the difference to the finest mesh against the element size h, log-log, for the tip's
// axial and lateral position at 10 cm depth and the base force at 5 and 10 cm (relative), with
// reference slopes of order 1 and 2 and the observed order (least-squares slope over the coarser
// meshes); and the tip's axial and lateral position against 1/h, where a position that grows like
// 1/h (a point load on the mesh) is a straight line. Measured as `needlesteer verify --only
// convergence` measures (study/verification_convergence.hpp): the first stored step whose depth
// reaches 5 or 10 cm, the mean |base force| over the 5 s (10 mm of insertion) ending there.
//
// A mesh series is the variants of a database whose resolved configurations differ only in
// tissue.mesh.cells_x/y/z of a generated box, at least three meshes with trial 0 stored.
#include <filesystem>
#include <string>
#include <vector>

#include "core/depth_measurement.hpp"
#include "core/pose.hpp"
#include "report/figure_inputs.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

/// One mesh of a series: trial 0 of one variant.
struct ConvergenceLevel {
  std::string variant, status;
  int tets = 0;
  double h = 0.0;          // m: cbrt(6 sqrt(2) V), V = box volume / tets
  DepthMeasurement at[2];  // at 5 and 10 cm depth (core/depth_measurement.hpp)
  Vec3 tip_end;            // m, the last stored step
  double wall_s = 0.0;
};

/// The quantities plotted, each as a difference to the finest mesh.
enum class ConvergenceQuantity { kTipAxial10, kTipLateral10, kForce5, kForce10 };
inline constexpr ConvergenceQuantity kConvergenceQuantities[] = {
    ConvergenceQuantity::kTipAxial10, ConvergenceQuantity::kTipLateral10, ConvergenceQuantity::kForce5,
    ConvergenceQuantity::kForce10};

struct ConvergenceSeries {
  std::string study, controller;
  std::vector<ConvergenceLevel> levels;  // coarsest first, the finest last
  /// |q(level) - q(finest)|: mm for the tip (axial x; lateral (y, z) distance), relative for the
  /// force; NaN when either run is not done or never reached the depth.
  double difference(std::size_t level, ConvergenceQuantity q) const;
};

/// The least-squares slope of log |q_h - q_finest| against log h over the coarser levels.
struct ObservedOrder {
  double order = 0.0;      // the slope (NaN with fewer than 2 usable levels)
  double std_error = 0.0;  // its standard error (NaN with fewer than 3)
  int levels = 0;          // levels used (finite, non-zero differences)
};
ObservedOrder observed_order(const ConvergenceSeries& s, ConvergenceQuantity q);

struct ConvergenceFigure {
  std::vector<ConvergenceSeries> series;  // in database, then controller display order
  std::vector<std::string> skipped;       // what was left out, and why
};

/// The mesh series of every database in `inputs`.
ConvergenceFigure convergence_figure(const FigureInputs& inputs);
/// Per level: the measurements and the plotted differences.
TextTable convergence_table(const ConvergenceFigure& fig);
/// Per series and quantity: the observed order.
TextTable convergence_order_table(const ConvergenceFigure& fig);
void draw_convergence_figure(const FigureInputs& inputs, const ConvergenceFigure& fig, const std::string& title,
                             const std::filesystem::path& png);

}  // namespace needlesteer::report
