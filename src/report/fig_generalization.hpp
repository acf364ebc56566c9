#pragma once
#include "core/layers.hpp"
// The generalization figure (studies/generalization_gel.yaml): mean end-of-insertion error per
// held-apart condition (a row) and controller (a column) as a heat map on a log colour scale,
// each box with its mean (mm), and for a guarded learned controller the share of control steps
// its fallback commanded. A generalization study names its variants <cell>+<controller>; such a
// database is drawn here and left out of the pooled Fig. 8/9 and Table II.
#include <filesystem>
#include <string>
#include <vector>

#include "core/trial.hpp"
#include "report/figure_inputs.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

struct GeneralizationBox {
  std::string cell, series, study;
  int done = 0, not_done = 0;            // finished trials; the others (failed, diverged, ...)
  double mean_mm = kNaN, max_mm = kNaN;  // end error over finished trials
  double handed_over_share = kNaN;       // controller.guard: fallback steps / all steps (NaN: no guard)
};

struct GeneralizationFigure {
  std::vector<std::string> cells, series;  // rows and columns, in the study's order
  std::vector<GeneralizationBox> boxes;    // row-major: cells x series (a missing pair: done = 0)
  const GeneralizationBox& at(std::size_t cell, std::size_t series) const {
    return boxes[cell * this->series.size() + series];
  }
};

GeneralizationFigure generalization_figure(const FigureInputs& inputs);
TextTable generalization_table(const GeneralizationFigure& fig);
void draw_generalization_figure(const GeneralizationFigure& fig, const std::string& title,
                                const std::filesystem::path& png);

}  // namespace needlesteer::report
