#include "report/fig_sweeps.hpp"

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
  void add(int panel, double x, const VariantRow& v, const std::string& study) {
    auto& e = entries_[{panel, x, v.controller}];
    if (e.studies.find(study) == std::string::npos) e.studies += (e.studies.empty() ? "" : ", ") + study;
    for (const auto& t : v.trials) {
      if (t.status == "done")
        e.distance.push_back(t.end_tip_error * 1e3);
      else
        ++e.not_done;
    }
  }
  std::vector<SweepBox> boxes(const FigureInputs& inputs) const {
    std::vector<SweepBox> out;
    for (const auto& [key, e] : entries_)
      out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), e.studies, e.not_done, box_stats(e.distance)});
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
        const auto [e, mu] = mismatch_ratios(*db, v);
        const bool e_differs = !nearly_equal(e, 1.0), mu_differs = !nearly_equal(mu, 1.0);
        if (e_differs && mu_differs) {
          fig.skipped.push_back(db->study_name() + "/" + v.name + ": both the stiffness and the friction differ");
          continue;
        }
        if (!mu_differs) pool.add(0, e, v, db->study_name());
        if (!e_differs) pool.add(1, mu, v, db->study_name());
      } else {
        if (!fixed_arc(v.scenario)) {
          fig.skipped.push_back(db->study_name() + "/" + v.name + ": not an arc of one curvature");
          continue;
        }
        const double E = v.scenario.young_modulus;
        auto it = std::find_if(fig.panel_values.begin(), fig.panel_values.end(), [&](double p) { return nearly_equal(p, E); });
        if (it == fig.panel_values.end()) {
          fig.panel_values.push_back(E);
          it = fig.panel_values.end() - 1;
        }
        pool.add(static_cast<int>(it - fig.panel_values.begin()), v.scenario.max_curvature, v, db->study_name());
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
    for (double E : fig.panel_values) fig.panel_titles.push_back("Tissue E = " + number_label(E / 1e3) + " kPa");
  } else {
    fig.boxes = pool.boxes(inputs);
  }
  return fig;
}

TextTable sweep_table(const SweepFigure& fig) {
  TextTable t;
  t.header = {"figure", fig.panel_quantity, "x", "controller", "studies", "n", "not_done", "mean_mm", "sd_mm",
              "min_mm", "q1_mm", "median_mm", "q3_mm", "max_mm"};
  for (const auto& b : fig.boxes) {
    const double panel = fig.panel_values[static_cast<size_t>(b.panel)];
    const std::string panel_text = fig.name == "mismatch" ? (b.panel == 0 ? "young_modulus" : "friction") : csv_number(panel);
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
  Figure figure(std::max(1600, 600 * panels), 900, title,
                "end-of-insertion distance error of the finished trials; box: quartiles; bar: median; diamond: "
                "mean; whiskers: 1.5 IQR; [n x]: trials that did not finish");
  std::vector<LegendEntry> legend;
  for (const auto& c : controllers) legend.push_back({controller_label(c), series_color(inputs.controller_index(c)), true});
  figure.legend(legend);
  const double slot = 0.8 / static_cast<double>(std::max<size_t>(controllers.size(), 1));
  for (int p = 0; p < panels; ++p) {
    std::vector<double> xs;
    std::map<double, int> unfinished;
    double y_max = 0.0;
    for (const auto& b : fig.boxes) {
      if (b.panel != p) continue;
      if (std::find(xs.begin(), xs.end(), b.x) == xs.end()) xs.push_back(b.x);
      unfinished[b.x] += b.not_done;
      if (b.distance.n > 0) y_max = std::max(y_max, b.distance.max);
    }
    std::sort(xs.begin(), xs.end());
    std::vector<std::string> names;
    for (double x : xs)
      names.push_back(number_label(x) + (unfinished[x] > 0 ? " [" + std::to_string(unfinished[x]) + " x]" : ""));
    Axes ax(figure.canvas(), figure.panel(0, p, 1, panels));
    ax.set_x_categories(names);
    ax.set_y(nice_ticks(0.0, y_max > 0.0 ? y_max : 1.0, 6));
    ax.frame(fig.panel_titles[static_cast<size_t>(p)], fig.x_label, "distance error at the end (mm)");
    for (const auto& b : fig.boxes) {
      if (b.panel != p || b.distance.n == 0) continue;
      const auto xi = std::find(xs.begin(), xs.end(), b.x) - xs.begin();
      const auto ci = std::find(controllers.begin(), controllers.end(), b.controller) - controllers.begin();
      const double center = static_cast<double>(xi) - 0.4 + slot * (static_cast<double>(ci) + 0.5);
      ax.box(center, slot * 0.7, b.distance, series_color(inputs.controller_index(b.controller)));
    }
    ax.spine();
  }
  figure.save(png);
}

}  // namespace needlesteer::report
