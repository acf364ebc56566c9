#include "report/fig_sweeps.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "report/plot_axes.hpp"
#include "report/plot_figure.hpp"

namespace needlesteer::report {
namespace {

std::string number_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Boxes keyed by (panel, x, controller), pooling the variants (and databases) that share one.
class BoxPool {
 public:
  void add(int panel, double x, const std::string& series, const VariantRow& v, const std::string& study) {
    auto& e = entries_[{panel, x, series}];
    if (e.studies.find(study) == std::string::npos) e.studies += (e.studies.empty() ? "" : ", ") + study;
    for (const auto& t : v.trials) {
      if (t.status == "done") e.distance.push_back(t.end_tip_error * 1e3);
      else ++e.not_done;
    }
  }
  std::vector<SweepBox> boxes(const FigureInputs& inputs) const {
    std::vector<SweepBox> out;
    for (const auto& [key, e] : entries_)
      out.push_back(
          {std::get<0>(key), std::get<1>(key), std::get<2>(key), e.studies, e.not_done, box_stats(e.distance)});
    std::stable_sort(out.begin(), out.end(), [&](const SweepBox& a, const SweepBox& b) {
      return std::tuple(a.panel, a.x, inputs.controller_index(a.controller)) <
             std::tuple(b.panel, b.x, inputs.controller_index(b.controller));
    });
    return out;
  }

 private:
  struct Entry {
    std::string studies;
    int not_done = 0;
    std::vector<double> distance;
  };
  std::map<std::tuple<int, double, std::string>, Entry> entries_;
};

}  // namespace

SweepFigure sweep_figure(const FigureInputs& inputs, SweepKind kind) {
  SweepFigure fig;
  BoxPool pool;
  if (kind == SweepKind::kMismatch) {
    fig.name = "mismatch";
    fig.panel_titles = {"Young's modulus: controller's model / world", "Shaft friction: controller's model / world"};
    fig.x_label = "controller's model / world";
    fig.panel_quantity = "ratio";
    fig.panel_values = {0.0, 1.0};
  } else {
    fig.name = "steerability";
    fig.x_label = "trajectory curvature (1/m)";
    fig.panel_quantity = "young_modulus_pa";
  }
  for (const auto& db : inputs.databases()) {
    if (sweep_kind(*db) != kind) continue;
    for (const auto& v : db->variants()) {
      if (v.scenario.dataset) continue;
      if (kind == SweepKind::kMismatch) {
        // A matched reference sits at its world's ratio (what the others meet there).
        const bool matched = matched_reference(*db, v);
        const auto [e, mu] = matched ? world_ratios(*db, v) : mismatch_ratios(*db, v);
        const std::string series = sweep_series(*db, v, kind);
        const bool e_differs = !nearly_equal(e, 1.0), mu_differs = !nearly_equal(mu, 1.0);
        if (e_differs && mu_differs) {
          fig.skipped.push_back(db->study_name() + "/" + v.name + ": both the stiffness and the friction differ");
          continue;
        }
        if (!mu_differs) pool.add(0, e, series, v, db->study_name());
        if (!e_differs) pool.add(1, mu, series, v, db->study_name());
      } else {
        if (!fixed_arc(v.scenario)) {
          fig.skipped.push_back(db->study_name() + "/" + v.name + ": not an arc of one curvature");
          continue;
        }
        const double E = v.scenario.young_modulus;
        auto it = std::find_if(fig.panel_values.begin(), fig.panel_values.end(),
                               [&](double p) { return nearly_equal(p, E); });
        if (it == fig.panel_values.end()) {
          fig.panel_values.push_back(E);
          it = fig.panel_values.end() - 1;
        }
        pool.add(static_cast<int>(it - fig.panel_values.begin()), v.scenario.max_curvature, sweep_series(*db, v, kind),
                 v, db->study_name());
      }
    }
  }
  if (kind == SweepKind::kSteerability) {
    // Panels in increasing stiffness.
    std::vector<double> sorted = fig.panel_values;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> rank(fig.panel_values.size());
    for (size_t i = 0; i < fig.panel_values.size(); ++i)
      rank[i] = static_cast<int>(std::find(sorted.begin(), sorted.end(), fig.panel_values[i]) - sorted.begin());
    fig.boxes = pool.boxes(inputs);
    for (auto& b : fig.boxes) b.panel = rank[static_cast<size_t>(b.panel)];
    fig.panel_values = sorted;
    std::stable_sort(fig.boxes.begin(), fig.boxes.end(), [&](const SweepBox& a, const SweepBox& b) {
      return std::tuple(a.panel, a.x, inputs.controller_index(a.controller)) <
             std::tuple(b.panel, b.x, inputs.controller_index(b.controller));
    });
    for (double E : fig.panel_values) fig.panel_titles.push_back("E = " + number_label(E / 1e3) + " kPa");
  } else {
    fig.boxes = pool.boxes(inputs);
  }
  return fig;
}

TextTable sweep_table(const SweepFigure& fig) {
  TextTable t;
  t.header = {"figure", fig.panel_quantity, "x",     "controller", "studies", "n",     "not_done", "mean_mm",
              "sd_mm",  "min_mm",           "q1_mm", "median_mm",  "q3_mm",   "max_mm"};
  for (const auto& b : fig.boxes) {
    const double panel = fig.panel_values[static_cast<size_t>(b.panel)];
    const std::string panel_text =
        fig.name == "mismatch" ? (b.panel == 0 ? "young_modulus" : "friction") : csv_number(panel);
    const BoxStats& s = b.distance;
    t.rows.push_back({fig.name, panel_text, csv_number(b.x), b.controller, b.study, std::to_string(s.n),
                      std::to_string(b.not_done), csv_number(s.mean), csv_number(s.sd), csv_number(s.min),
                      csv_number(s.q1), csv_number(s.median), csv_number(s.q3), csv_number(s.max)});
  }
  return t;
}

void draw_sweep_figure(const FigureInputs& inputs, const SweepFigure& fig, const std::string& title,
                       const std::filesystem::path& png) {
  const int panels = static_cast<int>(fig.panel_titles.size());
  std::vector<std::string> controllers;
  for (const auto& c : inputs.controllers())
    if (std::any_of(fig.boxes.begin(), fig.boxes.end(), [&](const SweepBox& b) { return b.controller == c; }))
      controllers.push_back(c);
  // The learned controllers' errors are mm where the inverse-FE ones are tenths: a second row
  // draws the model-based ones alone on their own scale.
  const auto learned = [](const std::string& c) { return c.starts_with("fcn") || c.starts_with("rfcn"); };
  const bool both = std::any_of(controllers.begin(), controllers.end(), learned) &&
                    !std::all_of(controllers.begin(), controllers.end(), learned);
  const int rows = both ? 2 : 1;
  Figure figure(std::max(1600, 700 * panels), rows == 2 ? 1350 : 900, title,
                "end distance error, finished trials; box: quartiles, bar: median, diamond: mean, whiskers 1.5 IQR" +
                    std::string(rows == 2 ? "; row 2: inverse-FE only" : ""));
  std::vector<LegendEntry> legend;
  for (const auto& c : controllers)
    legend.push_back({controller_label(c), series_color(inputs.controller_index(c)), true});
  figure.legend(legend);
  for (int row = 0; row < rows; ++row) {
    std::vector<std::string> shown;
    for (const auto& c : controllers)
      if (row == 0 || !learned(c)) shown.push_back(c);
    const double slot = 0.8 / static_cast<double>(std::max<size_t>(shown.size(), 1));
    for (int p = 0; p < panels; ++p) {
      std::vector<double> xs;
      int unfinished = 0, trials = 0;
      double y_max = 0.0;
      for (const auto& b : fig.boxes) {
        if (b.panel != p || std::find(shown.begin(), shown.end(), b.controller) == shown.end()) continue;
        if (std::find(xs.begin(), xs.end(), b.x) == xs.end()) xs.push_back(b.x);
        unfinished += b.not_done;
        trials += b.not_done + b.distance.n;
        // Row 2 is scaled to the whiskers (its outliers may leave the panel; the CSV has them).
        if (b.distance.n > 0) y_max = std::max(y_max, row == 0 ? b.distance.max : 1.1 * b.distance.whisker_hi);
      }
      std::sort(xs.begin(), xs.end());
      std::vector<std::string> names;
      for (double x : xs) names.push_back(number_label(x));
      Axes ax(figure.canvas(), figure.panel(row, p, rows, panels));
      ax.set_x_categories(names);
      ax.set_y(nice_ticks(0.0, y_max > 0.0 ? y_max : 1.0, 6));
      std::string panel_title = fig.panel_titles[static_cast<size_t>(p)];
      if (unfinished > 0)
        panel_title += " (" + std::to_string(unfinished) + " of " + std::to_string(trials) + " unfinished)";
      ax.frame(panel_title, fig.x_label, "distance error at the end (mm)");
      for (const auto& b : fig.boxes) {
        const auto ci = std::find(shown.begin(), shown.end(), b.controller) - shown.begin();
        if (b.panel != p || b.distance.n == 0 || ci == static_cast<long>(shown.size())) continue;
        const auto xi = std::find(xs.begin(), xs.end(), b.x) - xs.begin();
        const double center = static_cast<double>(xi) - 0.4 + slot * (static_cast<double>(ci) + 0.5);
        ax.box(center, slot * 0.7, b.distance, series_color(inputs.controller_index(b.controller)));
      }
      ax.spine();
    }
  }
  figure.save(png);
}

}  // namespace needlesteer::report
