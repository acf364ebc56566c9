#include "report/fig_convergence.hpp"
#include "core/layers.hpp"

#include <yaml-cpp/yaml.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "core/error.hpp"
#include "report/plot_axes.hpp"
#include "report/plot_figure.hpp"
#include "report/plot_text.hpp"

namespace needlesteer::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDepths[2] = {0.05, 0.10};  // m, as study/verification_convergence.hpp

std::string number(double v, const char* format = "%.3g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

struct Cells {
  int x = 0, y = 0, z = 0;
};

// The variant's box cells, and its resolved configuration without them (the series key).
bool mesh_key(const std::string& resolved_yaml, Cells& cells, std::string& key) {
  YAML::Node root;
  try {
    root = YAML::Load(resolved_yaml);
  } catch (const YAML::Exception& e) {
    throw InputError("resolved YAML", std::string("does not parse: ") + e.what());
  }
  if (!root.IsMap() || !root["tissue"] || !root["tissue"]["mesh"]) return false;
  YAML::Node mesh = root["tissue"]["mesh"];
  if (!mesh["source"] || mesh["source"].as<std::string>() != "box") return false;
  try {
    cells = {mesh["cells_x"].as<int>(), mesh["cells_y"].as<int>(), mesh["cells_z"].as<int>()};
  } catch (const YAML::Exception&) {
    return false;
  }
  for (const char* k : {"cells_x", "cells_y", "cells_z"}) mesh.remove(k);
  key = YAML::Dump(root);
  return true;
}

std::vector<StepSample> stored_steps(const RunDatabase& db, long long trial_id) {
  std::vector<StepSample> out;
  auto st = db.reader().prepare(
      "SELECT step, t, depth, tip_x, tip_y, tip_z, force_x, force_y, force_z FROM step WHERE trial_id = ?1 "
      "ORDER BY step");
  st.bind(1, trial_id);
  while (st.step()) {
    StepSample s;
    s.step = static_cast<int>(st.int_at(0));
    s.t = st.real_at(1);
    s.depth = st.real_at(2);
    s.tip = Vec3(st.real_at(3), st.real_at(4), st.real_at(5));
    s.base_force = Vec3(st.real_at(6), st.real_at(7), st.real_at(8));
    out.push_back(s);
  }
  return out;
}

std::string quantity_key(ConvergenceQuantity q) {
  switch (q) {
    case ConvergenceQuantity::kTipAxial10: return "tip_axial_10cm";
    case ConvergenceQuantity::kTipLateral10: return "tip_lateral_10cm";
    case ConvergenceQuantity::kForce5: return "force_5cm";
    case ConvergenceQuantity::kForce10: return "force_10cm";
  }
  return "";
}

double value_mm(double m) { return m * 1e3; }

}  // namespace

double ConvergenceSeries::difference(std::size_t level, ConvergenceQuantity q) const {
  const ConvergenceLevel& a = levels.at(level);
  const ConvergenceLevel& f = levels.back();
  if (a.status != "done" || f.status != "done") return kNaN;
  switch (q) {
    case ConvergenceQuantity::kTipAxial10: return value_mm(std::abs(a.at[1].tip.x() - f.at[1].tip.x()));
    case ConvergenceQuantity::kTipLateral10: {
      const Vec3 d = a.at[1].tip - f.at[1].tip;
      return value_mm(std::hypot(d.y(), d.z()));
    }
    case ConvergenceQuantity::kForce5: return std::abs(a.at[0].force - f.at[0].force) / f.at[0].force;
    case ConvergenceQuantity::kForce10: return std::abs(a.at[1].force - f.at[1].force) / f.at[1].force;
  }
  return kNaN;
}

ObservedOrder observed_order(const ConvergenceSeries& s, ConvergenceQuantity q) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i + 1 < s.levels.size(); ++i) {
    const double d = s.difference(i, q);
    if (std::isfinite(d) && d > 0.0) {
      x.push_back(std::log(s.levels[i].h));
      y.push_back(std::log(d));
    }
  }
  ObservedOrder o{kNaN, kNaN, static_cast<int>(x.size())};
  if (x.size() < 2) return o;
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  o.order = sxy / sxx;
  if (x.size() >= 3) {
    double ssr = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - my - o.order * (x[i] - mx);
      ssr += r * r;
    }
    o.std_error = std::sqrt(ssr / (n - 2.0) / sxx);
  }
  return o;
}

ConvergenceFigure convergence_figure(const FigureInputs& inputs) {
  ConvergenceFigure fig;
  for (const auto& db : inputs.databases()) {
    struct Group {
      std::string controller;
      std::vector<ConvergenceLevel> levels;
    };
    std::vector<std::pair<std::string, Group>> groups;  // by key, in variant order
    for (const auto& v : db->variants()) {
      if (v.scenario.dataset || !v.scenario.has_box) continue;
      auto st = db->reader().prepare("SELECT resolved_yaml FROM variant WHERE id = ?1");
      st.bind(1, v.id);
      if (!st.step()) continue;
      Cells cells;
      std::string key;
      if (!mesh_key(st.text_at(0), cells, key)) continue;
      const auto trial =
          std::find_if(v.trials.begin(), v.trials.end(), [](const TrialRow& t) { return t.trial_index == 0; });
      if (trial == v.trials.end()) {
        fig.skipped.push_back(db->study_name() + "/" + v.name + ": no trial 0");
        continue;
      }
      ConvergenceLevel level;
      level.variant = v.name;
      level.status = trial->status;
      level.tets = 6 * cells.x * cells.y * cells.z;
      const Vec3& size = v.scenario.box_size;
      level.h = std::cbrt(6.0 * std::sqrt(2.0) * size.x() * size.y() * size.z() / level.tets);
      const auto steps = stored_steps(*db, trial->id);
      for (int d = 0; d < 2; ++d) level.at[d] = measure_at_depth(steps, kDepths[d]);
      level.tip_end = steps.empty() ? Vec3::Constant(kNaN) : steps.back().tip;
      auto wt = db->reader().prepare("SELECT wall_s FROM trial WHERE id = ?1");
      wt.bind(1, trial->id);
      level.wall_s = wt.step() ? wt.real_at(0) : kNaN;
      auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
      if (it == groups.end()) it = groups.insert(groups.end(), {key, Group{v.controller, {}}});
      it->second.levels.push_back(std::move(level));
    }
    std::vector<ConvergenceSeries> found;
    for (auto& [key, g] : groups) {
      std::stable_sort(g.levels.begin(), g.levels.end(),
                       [](const ConvergenceLevel& a, const ConvergenceLevel& b) { return a.tets < b.tets; });
      bool distinct = true;
      for (std::size_t i = 1; i < g.levels.size(); ++i) distinct = distinct && g.levels[i].tets != g.levels[i - 1].tets;
      if (g.levels.size() < 3) continue;
      if (!distinct) {
        fig.skipped.push_back(db->study_name() + "/" + g.controller + ": two variants on the same mesh");
        continue;
      }
      found.push_back({db->study_name(), g.controller, std::move(g.levels)});
    }
    std::stable_sort(found.begin(), found.end(), [&](const ConvergenceSeries& a, const ConvergenceSeries& b) {
      return inputs.controller_index(a.controller) < inputs.controller_index(b.controller);
    });
    for (auto& s : found) fig.series.push_back(std::move(s));
  }
  return fig;
}

TextTable convergence_table(const ConvergenceFigure& fig) {
  TextTable t;
  t.header = {"study",
              "controller",
              "variant",
              "status",
              "tets",
              "h_mm",
              "tip_x_5cm_mm",
              "tip_y_5cm_mm",
              "tip_z_5cm_mm",
              "force_5cm_n",
              "tip_x_10cm_mm",
              "tip_y_10cm_mm",
              "tip_z_10cm_mm",
              "force_10cm_n",
              "tip_end_x_mm",
              "tip_end_y_mm",
              "tip_end_z_mm",
              "d_tip_axial_10cm_mm",
              "d_tip_lateral_10cm_mm",
              "d_force_5cm_rel",
              "d_force_10cm_rel",
              "wall_s"};
  for (const auto& s : fig.series)
    for (std::size_t i = 0; i < s.levels.size(); ++i) {
      const ConvergenceLevel& l = s.levels[i];
      std::vector<std::string> row{s.study,  s.controller,           l.variant,
                                   l.status, std::to_string(l.tets), csv_number(value_mm(l.h))};
      for (const auto& at : l.at) {
        for (int k = 0; k < 3; ++k) row.push_back(csv_number(value_mm(at.tip[k])));
        row.push_back(csv_number(at.force));
      }
      for (int k = 0; k < 3; ++k) row.push_back(csv_number(value_mm(l.tip_end[k])));
      for (const auto q : kConvergenceQuantities) row.push_back(csv_number(s.difference(i, q)));
      row.push_back(csv_number(l.wall_s));
      t.rows.push_back(std::move(row));
    }
  return t;
}

TextTable convergence_order_table(const ConvergenceFigure& fig) {
  TextTable t;
  t.header = {"study", "controller", "quantity", "levels", "observed_order", "std_error", "finest_two_difference"};
  for (const auto& s : fig.series)
    for (const auto q : kConvergenceQuantities) {
      const ObservedOrder o = observed_order(s, q);
      t.rows.push_back({s.study, s.controller, quantity_key(q), std::to_string(o.levels), csv_number(o.order),
                        csv_number(o.std_error), csv_number(s.difference(s.levels.size() - 2, q))});
    }
  return t;
}

namespace {

constexpr double kLogPad = 0.06;  // decades of room left and right of the data

// A log-h axis: x is log10(h in mm); set_x with no tick values, the ticks drawn here.
void log_h_ticks(cv::Mat& canvas, const Axes& ax, const Ticks& x, double y_lo, const PlotStyle& style) {
  const TextStyle ticks{style.font, style.tick_scale, style.text_thickness, style.ink};
  const cv::Rect plot = ax.plot_rect();
  const int base = plot.y + plot.height - 1;
  for (double h : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0, 20.0, 30.0, 40.0, 50.0}) {
    const double lx = std::log10(h);
    if (lx < x.lo || lx > x.hi) continue;
    const int px = static_cast<int>(std::lround(ax.to_px(lx, y_lo).x));
    cv::line(canvas, {px, plot.y}, {px, base}, style.grid, 1, cv::LINE_AA);
    cv::line(canvas, {px, base}, {px, base + 8}, style.ink, style.axis_thickness, cv::LINE_AA);
    draw_text(canvas, number(h, "%g"), {px, base + 14}, ticks, HAlign::kCenter, VAlign::kTop);
  }
}

void marker(cv::Mat& canvas, const Axes& ax, double x, double y, const cv::Scalar& color) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const cv::Point2d p = ax.to_px(x, y);
  cv::circle(canvas, {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))}, 7, color, cv::FILLED,
             cv::LINE_AA);
  cv::circle(canvas, {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))}, 7, default_style().white,
             1, cv::LINE_AA);
}

}  // namespace

void draw_convergence_figure(const FigureInputs& inputs, const ConvergenceFigure& fig, const std::string& title,
                             const std::filesystem::path& png) {
  const PlotStyle& style = default_style();
  Figure figure(1950, 1250, title,
                "trial 0 on each mesh; h: edge of the regular tet of the mean element volume; force: mean |F| over "
                "the 5 s (10 mm of insertion) before the depth");
  std::vector<LegendEntry> legend;
  const bool several_studies =
      std::any_of(fig.series.begin(), fig.series.end(), [&](const auto& s) { return s.study != fig.series[0].study; });
  const auto series_label = [&](const ConvergenceSeries& s) {
    return controller_label(s.controller) + (several_studies ? " (" + s.study + ")" : "");
  };
  const auto color = [&](std::size_t i) {
    return series_color(several_studies ? static_cast<int>(i) : inputs.controller_index(fig.series[i].controller));
  };
  for (std::size_t i = 0; i < fig.series.size(); ++i) legend.push_back({series_label(fig.series[i]), color(i), false});
  legend.push_back({"order 1 and 2 (reference slopes)", cv::Scalar(150, 150, 150), false});
  figure.legend(legend);

  double h_lo = std::numeric_limits<double>::infinity(), h_hi = 0.0;
  for (const auto& s : fig.series)
    for (const auto& l : s.levels) {
      h_lo = std::min(h_lo, value_mm(l.h));
      h_hi = std::max(h_hi, value_mm(l.h));
    }
  Ticks xlog;
  xlog.lo = std::log10(h_lo) - kLogPad;
  xlog.hi = std::log10(h_hi) + kLogPad;
  xlog.values.clear();

  const TextStyle note{style.font, style.tick_scale, style.text_thickness, style.ink};
  const struct {
    ConvergenceQuantity q;
    int row, col;
    const char* title;
    const char* ylabel;
  } loglog[] = {
      {ConvergenceQuantity::kTipAxial10, 0, 0, "Tip axial position at 10 cm depth", "|x - x finest| (mm)"},
      {ConvergenceQuantity::kTipLateral10, 0, 1, "Tip lateral position at 10 cm depth", "|(y,z) - finest| (mm)"},
      {ConvergenceQuantity::kForce5, 1, 0, "Base force at 5 cm depth", "|F - F finest| / F finest"},
      {ConvergenceQuantity::kForce10, 1, 1, "Base force at 10 cm depth", "|F - F finest| / F finest"},
  };
  for (const auto& p : loglog) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    std::vector<double> coarsest;  // per series, the coarsest level's difference: the slopes' anchor
    for (const auto& s : fig.series)
      for (std::size_t i = 0; i + 1 < s.levels.size(); ++i) {
        const double d = s.difference(i, p.q);
        if (!(d > 0.0) || !std::isfinite(d)) continue;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        if (i == 0) coarsest.push_back(d);
      }
    Axes ax(figure.canvas(), figure.panel(p.row, p.col, 2, 3));
    ax.set_x(xlog);
    double anchor = 0.0;
    for (double c : coarsest) anchor += std::log10(c) / static_cast<double>(coarsest.size());
    anchor = std::pow(10.0, anchor);
    const bool any = hi > 0.0;
    // The reference slopes run from the coarsest h down to the second finest.
    double h2 = h_hi;
    for (const auto& s : fig.series)
      if (s.levels.size() >= 2) h2 = std::min(h2, value_mm(s.levels[s.levels.size() - 2].h));
    if (any) {
      for (double order : {1.0, 2.0}) lo = std::min(lo, anchor * std::pow(h2 / h_hi, order));
      ax.set_y_log(decade_ticks(lo / 1.5, hi * 1.5));
    } else {
      ax.set_y_log(decade_ticks(1e-3, 1.0));
    }
    ax.frame(p.title, "element size h (mm)", p.ylabel);
    log_h_ticks(figure.canvas(), ax, xlog, ax.plot_rect().y, style);
    if (any)
      for (double order : {1.0, 2.0}) {
        const double xs[2] = {std::log10(h2), std::log10(h_hi)};
        const double ys[2] = {anchor * std::pow(h2 / h_hi, order), anchor};
        ax.line(xs, ys, cv::Scalar(150, 150, 150), 2, true);
        const cv::Point2d at = ax.to_px(xs[0], ys[0]);
        draw_text(figure.canvas(), "order " + number(order, "%g"),
                  {static_cast<int>(at.x) - 10, static_cast<int>(at.y) + (order == 1.0 ? -8 : 22)},
                  TextStyle{style.font, style.tick_scale, 1, cv::Scalar(120, 120, 120)}, HAlign::kRight);
      }
    int line_y = ax.plot_rect().y + ax.plot_rect().height - 14 - 28 * static_cast<int>(fig.series.size() - 1);
    for (std::size_t k = 0; k < fig.series.size(); ++k) {
      const auto& s = fig.series[k];
      std::vector<double> xs, ys;
      for (std::size_t i = 0; i + 1 < s.levels.size(); ++i) {
        xs.push_back(std::log10(value_mm(s.levels[i].h)));
        ys.push_back(s.difference(i, p.q));
      }
      ax.line(xs, ys, color(k));
      for (std::size_t i = 0; i < xs.size(); ++i) marker(figure.canvas(), ax, xs[i], ys[i], color(k));
      const ObservedOrder o = observed_order(s, p.q);
      TextStyle t = note;
      t.color = color(k);
      draw_text(figure.canvas(),
                series_label(s) + ": observed order " + number(o.order, "%.2f") + " +- " + number(o.std_error, "%.2f"),
                {ax.plot_rect().x + ax.plot_rect().width - 12, line_y}, t, HAlign::kRight);
      line_y += 28;
    }
    ax.spine();
  }

  // The positions themselves against 1/h: a point load's displacement, F / (E h), is a line
  // (the legend's colours name the series).
  const struct {
    int row;
    const char* title;
    const char* ylabel;
    int axis;
  } inverse[] = {{0, "Tip x at 10 cm against 1/h", "tip x, axial (mm)", 0},
                 {1, "Tip y at 10 cm against 1/h", "tip y, lateral (mm)", 1}};
  for (const auto& p : inverse) {
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0.0;
    double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
    for (const auto& s : fig.series)
      for (const auto& l : s.levels) {
        const double v = value_mm(l.at[1].tip[p.axis]);
        if (!std::isfinite(v) || l.status != "done") continue;
        x_lo = std::min(x_lo, 1.0 / l.h);
        x_hi = std::max(x_hi, 1.0 / l.h);
        y_lo = std::min(y_lo, v);
        y_hi = std::max(y_hi, v);
      }
    Axes ax(figure.canvas(), figure.panel(p.row, 2, 2, 3));
    if (!(x_hi > x_lo)) {
      x_lo = 0.0;
      x_hi = 1.0;
      y_lo = 0.0;
      y_hi = 1.0;
    }
    const double pad = 0.08 * (x_hi - x_lo), ypad = 0.15 * (y_hi - y_lo) + 1e-3;
    ax.set_x(nice_ticks(x_lo - pad, x_hi + pad, 6));
    ax.set_y(nice_ticks(y_lo - ypad, y_hi + ypad, 6));
    ax.frame(p.title, "1 / h (1/m)", p.ylabel);
    // The notes where the data are not: x grows with 1/h (bottom right), y falls (top left).
    const cv::Rect pr = ax.plot_rect();
    const bool bottom_right = p.axis == 0;
    const int note_x = bottom_right ? pr.x + pr.width - 12 : pr.x + 12;
    const HAlign note_align = bottom_right ? HAlign::kRight : HAlign::kLeft;
    int line_y = bottom_right ? pr.y + pr.height - 14 - 28 * static_cast<int>(fig.series.size()) : pr.y + 30;
    draw_text(figure.canvas(), std::string("dashed: least squares ") + (p.axis == 0 ? "x" : "y") + " = a + b / h",
              {note_x, line_y}, note, note_align);
    line_y += 28;
    for (std::size_t k = 0; k < fig.series.size(); ++k) {
      const auto& s = fig.series[k];
      std::vector<double> xs, ys;
      for (const auto& l : s.levels)
        if (l.status == "done" && std::isfinite(l.at[1].tip[p.axis])) {
          xs.push_back(1.0 / l.h);
          ys.push_back(value_mm(l.at[1].tip[p.axis]));
        }
      if (xs.size() >= 2) {
        // The least-squares line in 1/h, dashed, and its slope and scatter.
        const double n = static_cast<double>(xs.size());
        double mx = 0.0, my = 0.0, sxx = 0.0, sxy = 0.0, ssr = 0.0;
        for (std::size_t i = 0; i < xs.size(); ++i) {
          mx += xs[i] / n;
          my += ys[i] / n;
        }
        for (std::size_t i = 0; i < xs.size(); ++i) {
          sxx += (xs[i] - mx) * (xs[i] - mx);
          sxy += (xs[i] - mx) * (ys[i] - my);
        }
        const double b = sxy / sxx;
        for (std::size_t i = 0; i < xs.size(); ++i) ssr += std::pow(ys[i] - my - b * (xs[i] - mx), 2);
        const double lx[2] = {xs.front(), xs.back()};
        const double ly[2] = {my + b * (lx[0] - mx), my + b * (lx[1] - mx)};
        ax.line(lx, ly, color(k), 2, true);
        TextStyle t = note;
        t.color = color(k);
        // b: mm per 1/m, i.e. 1e3 mm^2.
        draw_text(figure.canvas(),
                  "b = " + number(b * 1e3, "%.3g") + " mm^2, rms " + number(std::sqrt(ssr / n), "%.3f") + " mm",
                  {note_x, line_y}, t, note_align);
        line_y += 28;
      }
      for (std::size_t i = 0; i < xs.size(); ++i) marker(figure.canvas(), ax, xs[i], ys[i], color(k));
    }
    ax.spine();
  }
  figure.save(png);
}

}  // namespace needlesteer::report
