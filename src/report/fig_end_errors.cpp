#include "report/fig_end_errors.hpp"
#include "core/layers.hpp"

#include <algorithm>

#include "report/plot_axes.hpp"
#include "report/plot_figure.hpp"

namespace needlesteer::report {

std::vector<EndErrorBoxes> end_error_boxes(const std::vector<const SeriesGroup*>& groups) {
  std::vector<EndErrorBoxes> out;
  for (const auto* g : groups) {
    std::vector<double> d, a;
    for (const auto& ref : g->trials) {
      d.push_back(ref.trial->end_tip_error * 1e3);
      a.push_back(ref.trial->end_theta1);
    }
    out.push_back({g->scenario, g->controller, box_stats(std::move(d)), box_stats(std::move(a))});
  }
  return out;
}

TextTable end_error_table(const std::vector<EndErrorBoxes>& boxes) {
  TextTable t;
  t.header = {"scenario", "controller", "metric", "unit", "n",          "mean",       "sd",      "min",
              "q1",       "median",     "q3",     "max",  "whisker_lo", "whisker_hi", "outliers"};
  for (const auto& b : boxes)
    for (int m = 0; m < 2; ++m) {
      const BoxStats& s = m == 0 ? b.distance : b.angle;
      t.rows.push_back({std::string(scenario_label(b.scenario)), b.controller, m == 0 ? "distance" : "angle",
                        m == 0 ? "mm" : "rad", std::to_string(s.n), csv_number(s.mean), csv_number(s.sd),
                        csv_number(s.min), csv_number(s.q1), csv_number(s.median), csv_number(s.q3), csv_number(s.max),
                        csv_number(s.whisker_lo), csv_number(s.whisker_hi), std::to_string(s.outliers.size())});
    }
  return t;
}

void draw_end_error_figure(const FigureInputs& inputs, const std::vector<EndErrorBoxes>& boxes,
                           const std::string& title, const std::filesystem::path& png) {
  std::vector<ScenarioKind> scenarios;
  std::vector<std::string> controllers;
  for (const auto& b : boxes) {
    if (std::find(scenarios.begin(), scenarios.end(), b.scenario) == scenarios.end()) scenarios.push_back(b.scenario);
    if (std::find(controllers.begin(), controllers.end(), b.controller) == controllers.end())
      controllers.push_back(b.controller);
  }
  std::sort(controllers.begin(), controllers.end(), [&](const std::string& a, const std::string& b) {
    return inputs.controller_index(a) < inputs.controller_index(b);
  });
  std::vector<std::string> names;
  for (auto s : scenarios) names.emplace_back(scenario_label(s));
  Figure fig(1600, 900, title,
             "box: quartiles; bar: median; diamond: mean; whiskers: data within 1.5 IQR; circles: outliers");
  std::vector<LegendEntry> legend;
  for (const auto& c : controllers)
    legend.push_back({controller_label(c), series_color(inputs.controller_index(c)), true});
  fig.legend(legend);
  const double slot = 0.8 / static_cast<double>(controllers.size());
  for (int metric = 0; metric < 2; ++metric) {
    Axes ax(fig.canvas(), fig.panel(0, metric, 1, 2));
    double y_max = 0.0;
    for (const auto& b : boxes) {
      const BoxStats& s = metric == 0 ? b.distance : b.angle;
      if (s.n > 0) y_max = std::max(y_max, s.max);
    }
    ax.set_x_categories(names);
    ax.set_y(nice_ticks(0.0, y_max > 0.0 ? y_max : 1.0, 6));
    ax.frame(metric == 0 ? "Distance at the end of insertion" : "Angle at the end of insertion", "",
             metric == 0 ? "distance error (mm)" : "angular error theta1 (rad)");
    for (const auto& b : boxes) {
      const auto si = std::find(scenarios.begin(), scenarios.end(), b.scenario) - scenarios.begin();
      const auto ci = std::find(controllers.begin(), controllers.end(), b.controller) - controllers.begin();
      const double center = static_cast<double>(si) - 0.4 + slot * (static_cast<double>(ci) + 0.5);
      ax.box(center, slot * 0.7, metric == 0 ? b.distance : b.angle,
             series_color(inputs.controller_index(b.controller)));
    }
    ax.spine();
  }
  fig.save(png);
}

}  // namespace needlesteer::report
