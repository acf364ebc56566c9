#pragma once
#include "core/layers.hpp"
// Figures of swept studies (issue 13): the end-of-insertion distance error as Tukey box plots
// against a swept quantity, one box per controller, a panel per second quantity.
//   mismatch      studies/mismatch_gel.yaml: the controller's model against the world. The
//                 ratio of a model-based controller (iso, obj) is its controller.internal_model
//                 scale; a learned one's model is its training data, the study's base world, so
//                 its ratio is base / this world. Panels: Young's modulus, friction. A
//                 model-based variant whose model is its world, in a world other than the base,
//                 is that world's reference: a "<kind> (model = world)" box at its world's ratio.
//   steerability  studies/steerability_gel.yaml: arcs of one fixed curvature per variant
//                 (min_curvature = max_curvature) against tissue stiffness (a panel per E).
// A database is one or the other (sweep_kind); its variants are left out of Fig. 8/9 and
// Table II, whose groups pool variants of the same controller.
#include <filesystem>
#include <string>
#include <vector>

#include "report/figure_inputs.hpp"
#include "report/series_stats.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

struct SweepBox {
  int panel = 0;
  double x = 0.0;          // the category's value (ratio, 1/m)
  std::string controller;  // kind, or matched_series(kind) for a matched reference
  std::string study;
  int not_done = 0;   // trials of these variants that did not finish (diverged, failed, ...)
  BoxStats distance;  // mm, finished trials
};

struct SweepFigure {
  std::string name;  // "mismatch" | "steerability"
  std::vector<std::string> panel_titles;
  std::string x_label, panel_quantity;  // the category axis; what differs between panels
  std::vector<double> panel_values;     // per panel: ratio kind (0 E, 1 friction) or E (Pa)
  std::vector<SweepBox> boxes;          // sorted by panel, x, controller order
  std::vector<std::string> skipped;     // variants left out, and why
};

/// The figure of every database of `kind` in `inputs` (empty boxes: none).
SweepFigure sweep_figure(const FigureInputs& inputs, SweepKind kind);
/// Exactly what is plotted, one row per box.
TextTable sweep_table(const SweepFigure& fig);
void draw_sweep_figure(const FigureInputs& inputs, const SweepFigure& fig, const std::string& title,
                       const std::filesystem::path& png);

}  // namespace needlesteer::report
