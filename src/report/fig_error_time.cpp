#include "report/fig_error_time.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>

#include "core/trial.hpp"
#include "report/plot_axes.hpp"
#include "report/plot_figure.hpp"

namespace needlesteer::report {
namespace {

struct LoadedTrial {
  std::vector<double> t, distance_mm, angle_rad;
  std::vector<int> handed_over;  // per stored step; -1: no guard
};

// The stored step's hand-over at time `at` (the last stored step at or before it); -1 past the
// trial's end or without a guard.
int handed_over_at(const LoadedTrial& lt, double at) {
  if (lt.t.empty() || at < lt.t.front() || at > lt.t.back()) return -1;
  const auto it = std::upper_bound(lt.t.begin(), lt.t.end(), at);
  return lt.handed_over[static_cast<std::size_t>(it - lt.t.begin()) - 1];
}

double median_spacing(const std::vector<double>& t) {
  std::vector<double> d;
  for (size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

std::string capitalized(std::string_view s) {
  std::string out(s);
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

}  // namespace

bool uses_log_axis(const std::vector<double>& levels) {
  double hi = 0.0, lo = 0.0;
  for (double p : levels)
    if (p > 0.0) {
      hi = std::max(hi, p);
      lo = lo == 0.0 ? p : std::min(lo, p);
    }
  return lo > 0.0 && hi > kLogAxisLevelRatio * lo;
}

std::vector<ErrorTimeCurve> error_time_curves(const std::vector<const SeriesGroup*>& groups,
                                              std::vector<std::string>& messages) {
  // Load every trial's series once; the grid of a scenario depends on all its controllers.
  std::map<int, std::vector<std::pair<const SeriesGroup*, std::vector<LoadedTrial>>>> by_scenario;
  for (const auto* g : groups) {
    std::vector<LoadedTrial> loaded;
    for (const auto& ref : g->trials) {
      LoadedTrial lt;
      for (const auto& s : ref.db->steps(ref.trial->id)) {
        if (!lt.t.empty() && !(s.t > lt.t.back())) continue;  // keep t strictly increasing
        lt.t.push_back(s.t);
        lt.distance_mm.push_back(s.tip_error * 1e3);
        lt.angle_rad.push_back(s.theta1);
        lt.handed_over.push_back(s.handed_over);
      }
      if (lt.t.size() < 2) {
        messages.push_back(ref.db->path().string() + ": trial " + std::to_string(ref.trial->trial_index) + " of " +
                           g->controller + " has fewer than 2 stored steps: left out of the time plots");
        continue;
      }
      loaded.push_back(std::move(lt));
    }
    if (!loaded.empty()) by_scenario[scenario_order(g->scenario)].emplace_back(g, std::move(loaded));
  }
  std::vector<ErrorTimeCurve> curves;
  for (auto& [order, entries] : by_scenario) {
    double t_end = 0.0, spacing = 0.0;
    for (const auto& [g, trials] : entries)
      for (const auto& lt : trials) {
        t_end = std::max(t_end, lt.t.back());
        const double dt = median_spacing(lt.t);
        if (dt > 0.0 && (spacing == 0.0 || dt < spacing)) spacing = dt;
      }
    const std::vector<double> grid = time_grid(t_end, spacing);
    for (const auto& [g, trials] : entries) {
      ErrorTimeCurve c{g->scenario, g->controller, grid, {}, {}, {}};
      std::vector<double> dist(trials.size()), ang(trials.size());
      for (double at : grid) {
        int guarded = 0, handed = 0;
        for (size_t k = 0; k < trials.size(); ++k) {
          dist[k] = interpolate(trials[k].t, trials[k].distance_mm, at);
          ang[k] = interpolate(trials[k].t, trials[k].angle_rad, at);
          const int h = handed_over_at(trials[k], at);
          guarded += h >= 0;
          handed += h == 1;
        }
        c.distance.push_back(mean_spread(dist));
        c.angle.push_back(mean_spread(ang));
        c.handed_over.push_back(guarded > 0 ? static_cast<double>(handed) / guarded : kNaN);
      }
      curves.push_back(std::move(c));
    }
  }
  return curves;
}

TextTable error_time_table(const std::vector<ErrorTimeCurve>& curves) {
  TextTable t;
  t.header = {"scenario",     "controller",       "t_s", "n", "distance_mean_mm", "distance_sd_mm", "angle_mean_rad",
              "angle_sd_rad", "handed_over_share"};
  for (const auto& c : curves)
    for (size_t i = 0; i < c.t.size(); ++i) {
      if (c.distance[i].n == 0) continue;  // nothing plotted there
      t.rows.push_back({std::string(scenario_label(c.scenario)), c.controller, csv_number(c.t[i]),
                        std::to_string(c.distance[i].n), csv_number(c.distance[i].mean), csv_number(c.distance[i].sd),
                        csv_number(c.angle[i].mean), csv_number(c.angle[i].sd), csv_number(c.handed_over[i])});
    }
  return t;
}

void draw_error_time_figure(const FigureInputs& inputs, const std::vector<ErrorTimeCurve>& curves,
                            const std::string& title, const std::filesystem::path& png) {
  std::vector<ScenarioKind> scenarios;
  for (const auto& c : curves)
    if (std::find(scenarios.begin(), scenarios.end(), c.scenario) == scenarios.end()) scenarios.push_back(c.scenario);
  const int n = static_cast<int>(scenarios.size());
  // One scenario: the two metrics side by side; several: metrics in rows, scenarios in columns.
  const bool single = n == 1;
  const int width = single ? 1600 : std::max(1600, 560 * n);
  const int height = single ? 800 : 1100;
  const bool any_guard = std::any_of(curves.begin(), curves.end(), [](const ErrorTimeCurve& c) {
    return std::any_of(c.handed_over.begin(), c.handed_over.end(), [](double h) { return std::isfinite(h); });
  });
  Figure fig(width, height, title,
             std::string("line: mean over trials; band: +/- 1 standard deviation; each trial's stored series "
                         "linearly interpolated onto a common time axis") +
                 (any_guard ? "; dots: at least 5% of a guarded controller's trials commanded by its fallback" : ""));
  std::vector<LegendEntry> legend;
  for (const auto& c : inputs.controllers())
    for (const auto& cv : curves)
      if (cv.controller == c) {
        legend.push_back({controller_label(c), series_color(inputs.controller_index(c)), false});
        break;
      }
  fig.legend(legend);
  for (int col = 0; col < n; ++col) {
    for (int metric = 0; metric < 2; ++metric) {
      const cv::Rect r = single ? fig.panel(0, metric, 1, 2) : fig.panel(metric, col, 2, n);
      Axes ax(fig.canvas(), r);
      double t_end = 0.0, y_max = 0.0;
      std::vector<double> levels, positive_means;  // per controller; every positive mean of the panel
      for (const auto& c : curves) {
        if (c.scenario != scenarios[static_cast<size_t>(col)]) continue;
        t_end = std::max(t_end, c.t.back());
        std::vector<double> means;
        for (const auto& m : metric == 0 ? c.distance : c.angle)
          if (m.n > 0) {
            y_max = std::max(y_max, m.mean + m.sd);
            means.push_back(m.mean);
            if (m.mean > 0.0) positive_means.push_back(m.mean);
          }
        if (means.empty()) continue;
        // The median over time: the level a reader compares, not the first instants' transient,
        // which every controller shares.
        const auto mid = means.begin() + static_cast<long>(means.size() / 2);
        std::nth_element(means.begin(), mid, means.end());
        levels.push_back(*mid);
      }
      ax.set_x(nice_ticks(0.0, t_end, 7));
      const bool log_axis = uses_log_axis(levels) && !positive_means.empty();
      if (log_axis) {
        // The bottom at the 5th percentile of the means, so the first instants near zero error
        // do not stretch the axis over decades nobody reads.
        const auto at = positive_means.begin() + static_cast<long>(positive_means.size() / 20);
        std::nth_element(positive_means.begin(), at, positive_means.end());
        ax.set_y_log(decade_ticks(*at, y_max));
      } else {
        ax.set_y(nice_ticks(0.0, y_max > 0.0 ? y_max : 1.0, 6));
      }
      const std::string panel_title =
          capitalized(scenario_label(scenarios[static_cast<size_t>(col)])) + (metric == 0 ? ": distance" : ": angle");
      const std::string y_label = std::string(metric == 0 ? "distance error (mm" : "angular error theta1 (rad") +
                                  (log_axis ? ", log scale)" : ")");
      ax.frame(panel_title, "time (s)", y_label);
      for (int pass = 0; pass < 2; ++pass)  // bands first, so no band hides a line
        for (const auto& c : curves) {
          if (c.scenario != scenarios[static_cast<size_t>(col)]) continue;
          const auto& ms = metric == 0 ? c.distance : c.angle;
          std::vector<double> mean(ms.size()), lo(ms.size()), hi(ms.size());
          for (size_t i = 0; i < ms.size(); ++i) {
            mean[i] = ms[i].mean;
            lo[i] = ms[i].mean - ms[i].sd;
            hi[i] = ms[i].mean + ms[i].sd;
          }
          const cv::Scalar color = series_color(inputs.controller_index(c.controller));
          if (pass == 0) {
            ax.band(c.t, lo, hi, color);
            continue;
          }
          ax.line(c.t, mean, color);
          for (size_t i = 0; i < ms.size(); ++i)  // where the guard handed steps over
            if (c.handed_over[i] >= kHandOverMark && ms[i].n > 0)
              cv::circle(fig.canvas(), ax.to_px(c.t[i], ms[i].mean), 5, color, cv::FILLED, cv::LINE_AA);
        }
      ax.spine();
    }
  }
  fig.save(png);
}

}  // namespace needlesteer::report
