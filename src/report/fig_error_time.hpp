#pragma once
#include "core/layers.hpp"
// Fig. 8 / Fig. 11 style: distance error (mm) and angular error theta_1 (rad) against time (s),
// one line per controller (mean over trials) with a +/- 1 sample-standard-deviation band, one
// panel column per scenario. Each trial's stored series is resampled by linear interpolation
// onto a time axis common to all controllers of a scenario; at a time past a trial's end that
// trial no longer counts (the CSV's n says how many trials each point averages). A panel whose
// controllers differ by over an order of magnitude gets a logarithmic y axis. A guarded learned
// controller's line carries a dot wherever at least 5% of its trials were commanded by the
// guard's fallback (controller.guard; the CSV has the share at every time).
#include <filesystem>
#include <string>
#include <vector>

#include "report/figure_inputs.hpp"
#include "report/series_stats.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

struct ErrorTimeCurve {
  ScenarioKind scenario = ScenarioKind::kStaticStraight;
  std::string controller;
  std::vector<double> t;             // s, the scenario's common axis
  std::vector<MeanSpread> distance;  // mm, per t
  std::vector<MeanSpread> angle;     // rad (theta_1), per t
  std::vector<double> handed_over;   // per t: the share of the trials there whose fallback commanded (NaN: no guard)
};

/// The share of a curve's trials handed over at which its line is marked.
inline constexpr double kHandOverMark = 0.05;

/// Curves of `groups`; trials without stored steps are reported in `messages` and left out.
std::vector<ErrorTimeCurve> error_time_curves(const std::vector<const SeriesGroup*>& groups,
                                              std::vector<std::string>& messages);
/// Exactly what is plotted: scenario, controller, t_s, n, distance mean/sd (mm), angle mean/sd (rad).
TextTable error_time_table(const std::vector<ErrorTimeCurve>& curves);
/// A panel's y axis is logarithmic when one controller's level (the median over time of its mean
/// error) is over this many times another's: open-loop's millimetres would flatten the closed-loop
/// controllers' hundredths.
inline constexpr double kLogAxisLevelRatio = 10.0;
/// Whether a panel whose controllers' levels are `levels` (any unit) uses a log axis.
bool uses_log_axis(const std::vector<double>& levels);
/// Draws the figure (1600+ x 1000 px) to `png`.
void draw_error_time_figure(const FigureInputs& inputs, const std::vector<ErrorTimeCurve>& curves,
                            const std::string& title, const std::filesystem::path& png);

}  // namespace needlesteer::report
