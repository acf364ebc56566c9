#pragma once
#include "core/layers.hpp"
// Anti-aliased Hershey text with alignment, and vertical (rotated) text for y-axis labels.
#include <opencv2/core.hpp>
#include <string>

namespace needlesteer::report {

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline };

struct TextStyle {
  int font = 0;
  double scale = 1.0;
  int thickness = 1;
  cv::Scalar color{0, 0, 0};
};

cv::Size text_size(const std::string& text, const TextStyle& s);
/// Draws `text` with its anchor point at `at` (px).
void draw_text(cv::Mat& img, const std::string& text, cv::Point at, const TextStyle& s, HAlign h = HAlign::kLeft,
               VAlign v = VAlign::kBaseline);
/// Draws `text` rotated 90 degrees counter-clockwise (reading bottom to top), centred on `at`.
/// Assumes a light background (dark text is combined with a per-pixel minimum).
void draw_vertical_text(cv::Mat& img, const std::string& text, cv::Point at, const TextStyle& s);

}  // namespace needlesteer::report
