#include "report/plot_text.hpp"
#include "core/layers.hpp"

#include <opencv2/imgproc.hpp>

namespace needlesteer::report {

cv::Size text_size(const std::string& text, const TextStyle& s) {
  int baseline = 0;
  return cv::getTextSize(text, s.font, s.scale, s.thickness, &baseline);
}

void draw_text(cv::Mat& img, const std::string& text, cv::Point at, const TextStyle& s, HAlign h, VAlign v) {
  const cv::Size sz = text_size(text, s);
  cv::Point org = at;
  if (h == HAlign::kCenter) org.x -= sz.width / 2;
  if (h == HAlign::kRight) org.x -= sz.width;
  if (v == VAlign::kTop) org.y += sz.height;
  if (v == VAlign::kMiddle) org.y += sz.height / 2;
  cv::putText(img, text, org, s.font, s.scale, s.color, s.thickness, cv::LINE_AA);
}

void draw_vertical_text(cv::Mat& img, const std::string& text, cv::Point at, const TextStyle& s) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(text, s.font, s.scale, s.thickness, &baseline);
  const int pad = 4;
  cv::Mat horizontal(sz.height + baseline + 2 * pad, sz.width + 2 * pad, img.type(), cv::Scalar::all(255));
  cv::putText(horizontal, text, {pad, pad + sz.height}, s.font, s.scale, s.color, s.thickness, cv::LINE_AA);
  cv::Mat vertical;
  cv::rotate(horizontal, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(at.x - vertical.cols / 2, at.y - vertical.rows / 2, vertical.cols, vertical.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.empty()) return;
  const cv::Rect src(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height);
  cv::Mat target = img(clipped);
  cv::min(target, vertical(src), target);
}

}  // namespace needlesteer::report
