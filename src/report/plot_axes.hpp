#pragma once
#include "core/layers.hpp"
// One panel of a figure on a cv::Mat: data-to-pixel mapping, grid, ticks with numbers, axis
// labels with units, and the marks (lines, shaded bands, box plots). Data are drawn into the plot
// area only (clipped); call frame() first and spine() after the data.
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "report/nice_ticks.hpp"
#include "report/plot_style.hpp"
#include "report/series_stats.hpp"

namespace needlesteer::report {

class Axes {
 public:
  /// `panel` (px) includes the room for the panel title, tick numbers and axis labels.
  Axes(cv::Mat& canvas, cv::Rect panel, const PlotStyle& style = default_style());

  void set_x(const Ticks& t) { x_ = t; }
  void set_y(const Ticks& t) {
    y_ = t;
    log_y_ = false;
  }
  /// A logarithmic y axis over the positive range of `t` (decade_ticks); values at or below t.lo
  /// are drawn at the axis' bottom, NaN still breaks a line.
  void set_y_log(const Ticks& t) {
    y_ = t;
    log_y_ = true;
  }
  /// A categorical x axis: category i sits at x = i, the range is [-0.5, n - 0.5].
  void set_x_categories(std::vector<std::string> names);

  /// Grid, tick marks and numbers, axis labels and the panel title.
  void frame(const std::string& title, const std::string& xlabel, const std::string& ylabel);
  /// The axis lines, drawn again over the data.
  void spine();

  /// A polyline through finite points (NaN breaks the line). thickness <= 0: style default.
  void line(std::span<const double> x, std::span<const double> y, const cv::Scalar& color, int thickness = 0,
            bool dashed = false);
  /// A translucent band between lo(x) and hi(x) (NaN breaks the band).
  void band(std::span<const double> x, std::span<const double> lo, std::span<const double> hi, const cv::Scalar& color,
            double alpha = -1.0);
  /// A Tukey box plot centred at data x = `center`, `width` in data units.
  void box(double center, double width, const BoxStats& b, const cv::Scalar& color);

  cv::Rect plot_rect() const { return plot_; }
  /// Data -> pixel coordinates of the canvas (fractional).
  cv::Point2d to_px(double x, double y) const;

 private:
  cv::Point2d to_local(double x, double y) const;  // relative to the plot area
  cv::Mat& canvas_;
  cv::Rect panel_, plot_;
  const PlotStyle& style_;
  Ticks x_, y_;
  bool log_y_ = false;
  std::vector<std::string> categories_;
};

/// Sub-pixel (shift 4) anti-aliased polyline; dashed with 14 px dashes and 9 px gaps if asked.
void draw_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, int thickness,
                   bool dashed = false);

}  // namespace needlesteer::report
