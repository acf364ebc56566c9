#pragma once
#include "core/layers.hpp"
// A whole figure: white canvas, title (study and trial count), a one-line caption, a shared
// legend, and a grid of panels. Saved as PNG (deterministic bytes: no timestamps, fixed params).
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "report/plot_style.hpp"

namespace needlesteer::report {

struct LegendEntry {
  std::string label;
  cv::Scalar color;
  bool patch = false;  // a filled swatch (box plots) instead of a line sample
};

class Figure {
 public:
  Figure(int width, int height, std::string title, std::string caption, const PlotStyle& style = default_style());

  /// Draws the legend as one centred row under the title.
  void legend(const std::vector<LegendEntry>& entries);
  /// The pixel rectangle of panel (row, col) of a rows x cols grid below the header.
  cv::Rect panel(int row, int col, int rows, int cols) const;

  cv::Mat& canvas() { return canvas_; }
  const cv::Mat& canvas() const { return canvas_; }
  /// Writes a PNG; throws std::runtime_error if it cannot be written.
  void save(const std::filesystem::path& file) const;

 private:
  cv::Mat canvas_;
  const PlotStyle& style_;
  int header_ = 0;  // px used by title, caption and legend
};

}  // namespace needlesteer::report
