#pragma once
#include "core/layers.hpp"
// Fig. 9 style: end-of-insertion errors per scenario and controller as Tukey box plots
// (box: quartiles, bar: median, diamond: mean, whiskers: furthest data within 1.5 IQR,
// circles: outliers), distance |q_target - q_tip| (mm) and theta_1 (rad), from trial.end_tip_error
// and trial.end_theta1 of the finished trials.
#include <filesystem>
#include <string>
#include <vector>

#include "report/figure_inputs.hpp"
#include "report/series_stats.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

struct EndErrorBoxes {
  ScenarioKind scenario = ScenarioKind::kStaticStraight;
  std::string controller;
  BoxStats distance;  // mm
  BoxStats angle;     // rad
};

std::vector<EndErrorBoxes> end_error_boxes(const std::vector<const SeriesGroup*>& groups);
/// Exactly what is plotted: one row per scenario, controller and metric with the box statistics.
TextTable end_error_table(const std::vector<EndErrorBoxes>& boxes);
void draw_end_error_figure(const FigureInputs& inputs, const std::vector<EndErrorBoxes>& boxes,
                           const std::string& title, const std::filesystem::path& png);

}  // namespace needlesteer::report
