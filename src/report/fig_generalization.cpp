#include "report/fig_generalization.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "report/plot_figure.hpp"
#include "report/plot_text.hpp"

namespace needlesteer::report {
namespace {

std::size_t index_of(std::vector<std::string>& list, const std::string& s) {
  const auto it = std::find(list.begin(), list.end(), s);
  if (it != list.end()) return static_cast<std::size_t>(it - list.begin());
  list.push_back(s);
  return list.size() - 1;
}

// A colour for a mean error on a log scale from 0.01 to 10 mm: cool (near) to hot (far), the
// viridis-like ramp of five Okabe-Ito-compatible stops (BGR).
cv::Scalar error_colour(double mm) {
  if (!std::isfinite(mm)) return {235, 235, 235};
  const double u = std::clamp((std::log10(std::max(mm, 1e-6)) + 2.0) / 3.0, 0.0, 1.0);
  static const cv::Vec3d stops[] = {{140, 200, 60}, {160, 190, 90}, {120, 200, 230}, {60, 140, 240}, {50, 50, 200}};
  const double x = u * 4.0;
  const int i = std::min(static_cast<int>(x), 3);
  const double f = x - i;
  const cv::Vec3d c = stops[i] * (1.0 - f) + stops[i + 1] * f;
  return {c[0], c[1], c[2]};
}

std::string mm_text(double mm) {
  if (!std::isfinite(mm)) return "-";
  return fixed_number(mm, mm < 0.095 ? 3 : mm < 9.5 ? 2 : 1);
}

}  // namespace

GeneralizationFigure generalization_figure(const FigureInputs& inputs) {
  GeneralizationFigure fig;
  struct Raw {
    std::size_t cell, series;
    GeneralizationBox box;
  };
  std::vector<Raw> raw;
  for (const auto& db : inputs.databases()) {
    if (sweep_kind(*db) != SweepKind::kGeneralization) continue;
    for (const VariantRow& v : db->variants()) {
      Raw r;
      split_generalization_name(v.name, r.box.cell, r.box.series);
      r.cell = index_of(fig.cells, r.box.cell);
      r.series = index_of(fig.series, r.box.series);
      r.box.study = db->study_name();
      double sum = 0.0, largest = 0.0;
      long long handed = 0, steps = 0;
      bool guarded = false;
      for (const TrialRow& t : v.trials) {
        if (t.handed_over_steps >= 0) {
          guarded = true;
          handed += t.handed_over_steps;
          steps += t.n_steps;
        }
        if (t.status != "done" || !std::isfinite(t.end_tip_error)) {
          ++r.box.not_done;
          continue;
        }
        ++r.box.done;
        sum += t.end_tip_error * 1e3;
        largest = std::max(largest, t.end_tip_error * 1e3);
      }
      if (r.box.done > 0) {
        r.box.mean_mm = sum / r.box.done;
        r.box.max_mm = largest;
      }
      if (guarded && steps > 0) r.box.handed_over_share = static_cast<double>(handed) / static_cast<double>(steps);
      raw.push_back(std::move(r));
    }
  }
  fig.boxes.assign(fig.cells.size() * fig.series.size(), GeneralizationBox{});
  for (std::size_t c = 0; c < fig.cells.size(); ++c)
    for (std::size_t s = 0; s < fig.series.size(); ++s) {
      fig.boxes[c * fig.series.size() + s].cell = fig.cells[c];
      fig.boxes[c * fig.series.size() + s].series = fig.series[s];
    }
  for (Raw& r : raw) fig.boxes[r.cell * fig.series.size() + r.series] = std::move(r.box);
  return fig;
}

TextTable generalization_table(const GeneralizationFigure& fig) {
  TextTable t;
  t.header = {
      "cell", "controller", "study", "done", "not_done", "end_error_mean_mm", "end_error_max_mm", "handed_over_share"};
  for (const GeneralizationBox& b : fig.boxes)
    t.rows.push_back({b.cell, b.series, b.study, std::to_string(b.done), std::to_string(b.not_done),
                      csv_number(b.mean_mm), csv_number(b.max_mm), csv_number(b.handed_over_share)});
  return t;
}

void draw_generalization_figure(const GeneralizationFigure& fig, const std::string& title,
                                const std::filesystem::path& png) {
  const PlotStyle& st = default_style();
  const int label_w = 220, box_w = 230, box_h = 64, top = 40, bar_h = 90;
  const int cols = static_cast<int>(fig.series.size()), rows = static_cast<int>(fig.cells.size());
  const int width = std::max(1300, label_w + cols * box_w + 200);
  // The body below the header: the column titles, the grid, the colour bar.
  cv::Mat grid(top + rows * box_h + bar_h, width, CV_8UC3, st.white);
  const TextStyle head{st.font, st.label_scale, st.text_thickness, st.ink};
  const TextStyle cell_text{st.font, st.tick_scale, st.text_thickness, st.ink};
  const int x0 = (width - label_w - cols * box_w) / 2 + label_w;
  for (int s = 0; s < cols; ++s)
    draw_text(grid, fig.series[static_cast<std::size_t>(s)], {x0 + s * box_w + box_w / 2, top - 12}, head,
              HAlign::kCenter);
  for (int c = 0; c < rows; ++c) {
    const int y = top + c * box_h;
    draw_text(grid, fig.cells[static_cast<std::size_t>(c)], {x0 - 14, y + box_h / 2}, head, HAlign::kRight,
              VAlign::kMiddle);
    for (int s = 0; s < cols; ++s) {
      const GeneralizationBox& b = fig.at(static_cast<std::size_t>(c), static_cast<std::size_t>(s));
      const cv::Rect r(x0 + s * box_w + 2, y + 2, box_w - 4, box_h - 4);
      cv::rectangle(grid, r, error_colour(b.mean_mm), cv::FILLED);
      std::string text = mm_text(b.mean_mm);
      if (std::isfinite(b.handed_over_share)) text += " (" + fixed_number(100.0 * b.handed_over_share, 1) + "%)";
      if (b.not_done > 0) text += " !" + std::to_string(b.not_done);
      draw_text(grid, text, {r.x + r.width / 2, r.y + r.height / 2}, cell_text, HAlign::kCenter, VAlign::kMiddle);
    }
  }
  // Colour bar: 0.01, 0.1, 1, 10 mm.
  const int by = top + rows * box_h + 24, bx = x0, bw = cols * box_w;
  for (int i = 0; i < bw; ++i) {
    const double mm = std::pow(10.0, -2.0 + 3.0 * i / (bw - 1));
    cv::line(grid, {bx + i, by}, {bx + i, by + 18}, error_colour(mm));
  }
  for (int k = 0; k <= 3; ++k) {
    const int x = bx + k * (bw - 1) / 3;
    draw_text(grid,
              k == 0   ? "0.01 mm"
              : k == 1 ? "0.1"
              : k == 2 ? "1"
                       : "10 mm",
              {x, by + 44}, cell_text, HAlign::kCenter);
  }
  // Under the figure's header (title and caption: under 140 px), then cropped to the grid's end.
  Figure f(width, 140 + grid.rows, title,
           "mean end error (mm) of finished trials; (x%): steps handed to the fallback; !n: n unfinished");
  const int y0 = f.panel(0, 0, 1, 1).y;
  grid.copyTo(f.canvas()(cv::Rect(0, y0, width, grid.rows)));
  f.canvas() = f.canvas()(cv::Rect(0, 0, width, y0 + grid.rows + 10)).clone();
  f.save(png);
}

}  // namespace needlesteer::report
