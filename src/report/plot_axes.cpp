#include "report/plot_axes.hpp"
#include "core/layers.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "report/plot_text.hpp"

namespace needlesteer::report {
namespace {

constexpr int kShift = 4;  // sub-pixel bits of cv::line / cv::fillPoly
constexpr double kScale = 1 << kShift;

cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}

TextStyle text_style(const PlotStyle& s, double scale, int thickness = 0) {
  return {s.font, scale, thickness > 0 ? thickness : s.text_thickness, s.ink};
}

}  // namespace

void draw_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, int thickness,
                   bool dashed) {
  if (pts.size() < 2) return;
  if (!dashed) {
    std::vector<cv::Point> p;
    p.reserve(pts.size());
    for (const auto& q : pts) p.push_back(fixed(q));
    cv::polylines(img, p, false, color, thickness, cv::LINE_AA, kShift);
    return;
  }
  const double dash = 14.0, gap = 9.0;
  double phase = 0.0;  // distance into the current dash+gap period
  for (size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], d = pts[i] - pts[i - 1];
    const double len = std::hypot(d.x, d.y);
    double s = 0.0;
    while (s < len) {
      const bool on = phase < dash;
      const double run = std::min(len - s, on ? dash - phase : dash + gap - phase);
      if (on)
        cv::line(img, fixed(a + d * (s / len)), fixed(a + d * ((s + run) / len)), color, thickness, cv::LINE_AA,
                 kShift);
      s += run;
      phase = std::fmod(phase + run, dash + gap);
    }
  }
}

Axes::Axes(cv::Mat& canvas, cv::Rect panel, const PlotStyle& style) : canvas_(canvas), panel_(panel), style_(style) {
  // Room left for tick numbers + the vertical label, below for numbers + label, above for the title.
  const int left = 120, bottom = 78, top = 46, right = 22;
  plot_ = cv::Rect(panel.x + left, panel.y + top, panel.width - left - right, panel.height - top - bottom);
}

void Axes::set_x_categories(std::vector<std::string> names) {
  categories_ = std::move(names);
  x_.lo = -0.5;
  x_.hi = static_cast<double>(categories_.size()) - 0.5;
  x_.values.clear();
}

cv::Point2d Axes::to_local(double x, double y) const {
  const double u = (x - x_.lo) / (x_.hi - x_.lo);
  const double v = log_y_
                       ? (std::log10(std::max(y, y_.lo)) - std::log10(y_.lo)) / (std::log10(y_.hi) - std::log10(y_.lo))
                       : (y - y_.lo) / (y_.hi - y_.lo);
  return {u * (plot_.width - 1), (1.0 - v) * (plot_.height - 1)};
}

cv::Point2d Axes::to_px(double x, double y) const { return to_local(x, y) + cv::Point2d(plot_.x, plot_.y); }

void Axes::frame(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  const TextStyle ticks = text_style(style_, style_.tick_scale);
  const TextStyle labels = text_style(style_, style_.label_scale);
  cv::rectangle(canvas_, plot_, style_.white, cv::FILLED);
  for (double v : y_.values) {
    const int py = static_cast<int>(std::lround(to_px(x_.lo, v).y));
    cv::line(canvas_, {plot_.x, py}, {plot_.x + plot_.width - 1, py}, style_.grid, 1, cv::LINE_AA);
    cv::line(canvas_, {plot_.x - 8, py}, {plot_.x, py}, style_.ink, style_.axis_thickness, cv::LINE_AA);
    // A decade tick shows its own digits ("10", "1", "0.01"), not the smallest one's.
    const int decimals = log_y_ ? std::max(0, -static_cast<int>(std::floor(std::log10(v) + 1e-9))) : y_.decimals;
    draw_text(canvas_, format_tick(v, decimals), {plot_.x - 14, py}, ticks, HAlign::kRight, VAlign::kMiddle);
  }
  const int base = plot_.y + plot_.height - 1;
  if (categories_.empty()) {
    for (double v : x_.values) {
      const int px = static_cast<int>(std::lround(to_px(v, y_.lo).x));
      cv::line(canvas_, {px, plot_.y}, {px, base}, style_.grid, 1, cv::LINE_AA);
      cv::line(canvas_, {px, base}, {px, base + 8}, style_.ink, style_.axis_thickness, cv::LINE_AA);
      draw_text(canvas_, format_tick(v, x_.decimals), {px, base + 14}, ticks, HAlign::kCenter, VAlign::kTop);
    }
  } else {
    for (size_t i = 0; i < categories_.size(); ++i) {
      const int px = static_cast<int>(std::lround(to_px(static_cast<double>(i), y_.lo).x));
      draw_text(canvas_, categories_[i], {px, base + 14}, labels, HAlign::kCenter, VAlign::kTop);
    }
  }
  if (!xlabel.empty())
    draw_text(canvas_, xlabel, {plot_.x + plot_.width / 2, panel_.y + panel_.height - 10}, labels, HAlign::kCenter);
  if (!ylabel.empty()) draw_vertical_text(canvas_, ylabel, {panel_.x + 20, plot_.y + plot_.height / 2}, labels);
  if (!title.empty())
    draw_text(canvas_, title, {plot_.x + plot_.width / 2, panel_.y + 30},
              text_style(style_, style_.panel_scale, style_.title_thickness - 0), HAlign::kCenter);
  spine();
}

void Axes::spine() { cv::rectangle(canvas_, plot_, style_.ink, style_.axis_thickness, cv::LINE_AA); }

void Axes::line(std::span<const double> x, std::span<const double> y, const cv::Scalar& color, int thickness,
                bool dashed) {
  cv::Mat roi = canvas_(plot_);
  const int th = thickness > 0 ? thickness : style_.line_thickness;
  std::vector<cv::Point2d> run;
  for (size_t i = 0; i <= x.size(); ++i) {
    if (i < x.size() && std::isfinite(x[i]) && std::isfinite(y[i])) {
      run.push_back(to_local(x[i], y[i]));
      continue;
    }
    draw_polyline(roi, run, color, th, dashed);
    run.clear();
  }
}

void Axes::band(std::span<const double> x, std::span<const double> lo, std::span<const double> hi,
                const cv::Scalar& color, double alpha) {
  cv::Mat roi = canvas_(plot_);
  cv::Mat overlay = roi.clone();
  std::vector<std::vector<cv::Point>> polys;
  std::vector<cv::Point> upper, lower;
  auto flush = [&] {
    if (upper.size() >= 2) {
      std::vector<cv::Point> poly(upper);
      poly.insert(poly.end(), lower.rbegin(), lower.rend());
      polys.push_back(std::move(poly));
    }
    upper.clear();
    lower.clear();
  };
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(lo[i]) && std::isfinite(hi[i])) {
      upper.push_back(fixed(to_local(x[i], hi[i])));
      lower.push_back(fixed(to_local(x[i], lo[i])));
    } else {
      flush();
    }
  }
  flush();
  if (polys.empty()) return;
  cv::fillPoly(overlay, polys, color, cv::LINE_AA, kShift);
  const double a = alpha >= 0.0 ? alpha : style_.band_alpha;
  cv::addWeighted(overlay, a, roi, 1.0 - a, 0.0, roi);
}

void Axes::box(double center, double width, const BoxStats& b, const cv::Scalar& color) {
  if (b.n == 0) return;
  cv::Mat roi = canvas_(plot_);
  const double x0 = center - width / 2, x1 = center + width / 2;
  const cv::Point2d q1a = to_local(x0, b.q1), q3b = to_local(x1, b.q3);
  const cv::Rect box_px(cv::Point(static_cast<int>(std::lround(q1a.x)), static_cast<int>(std::lround(q3b.y))),
                        cv::Point(static_cast<int>(std::lround(q3b.x)), static_cast<int>(std::lround(q1a.y))));
  cv::Mat overlay = roi.clone();
  cv::rectangle(overlay, box_px, color, cv::FILLED);
  cv::addWeighted(overlay, 0.35, roi, 0.65, 0.0, roi);
  const int th = 2;
  cv::rectangle(roi, box_px, color, th, cv::LINE_AA);
  draw_polyline(roi, {to_local(x0, b.median), to_local(x1, b.median)}, style_.ink, 3);
  const double cap = width * 0.25;
  for (double w : {b.whisker_lo, b.whisker_hi}) {
    const double edge = w < b.q1 ? b.q1 : b.q3;
    draw_polyline(roi, {to_local(center, edge), to_local(center, w)}, color, th);
    draw_polyline(roi, {to_local(center - cap, w), to_local(center + cap, w)}, color, th);
  }
  for (double o : b.outliers) {
    const cv::Point2d p = to_local(center, o);
    cv::circle(roi, fixed(p), static_cast<int>(4 * kScale), color, 2, cv::LINE_AA, kShift);
  }
  // The mean as a small diamond, as many box plots in papers show it.
  const cv::Point2d m = to_local(center, b.mean);
  std::vector<cv::Point> diamond{fixed(m + cv::Point2d(0, -6)), fixed(m + cv::Point2d(6, 0)),
                                 fixed(m + cv::Point2d(0, 6)), fixed(m + cv::Point2d(-6, 0))};
  cv::fillConvexPoly(roi, diamond, style_.white, cv::LINE_AA, kShift);
  cv::polylines(roi, diamond, true, style_.ink, 2, cv::LINE_AA, kShift);
}

}  // namespace needlesteer::report
