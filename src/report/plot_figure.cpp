#include "report/plot_figure.hpp"
#include "core/layers.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include "report/plot_text.hpp"

namespace needlesteer::report {

Figure::Figure(int width, int height, std::string title, std::string caption, const PlotStyle& style)
    : canvas_(height, width, CV_8UC3, style.white), style_(style) {
  TextStyle t{style.font, style.title_scale, style.title_thickness, style.ink};
  while (text_size(title, t).width > width - 40 && t.scale > 0.5) t.scale *= 0.95;  // long study lists
  draw_text(canvas_, title, {width / 2, 18}, t, HAlign::kCenter, VAlign::kTop);
  header_ = 18 + text_size(title, t).height + 14;
  if (!caption.empty()) {
    const TextStyle c{style.font, style.tick_scale, 1, cv::Scalar(90, 90, 90)};
    draw_text(canvas_, caption, {width / 2, header_}, c, HAlign::kCenter, VAlign::kTop);
    header_ += text_size(caption, c).height + 12;
  }
}

void Figure::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  TextStyle t{style_.font, style_.label_scale, style_.text_thickness, style_.ink};
  const int sample = 44, gap = 12, spacing = 42;
  int total = 0;
  for (;;) {  // shrink the labels until the row fits the canvas
    total = -spacing;
    for (const auto& e : entries) total += sample + gap + text_size(e.label, t).width + spacing;
    if (total <= canvas_.cols - 40 || t.scale < 0.5) break;
    t.scale *= 0.95;
  }
  int x = (canvas_.cols - total) / 2;
  const int h = text_size("Ag", t).height;
  const int y = header_ + h + 4;  // baseline
  for (const auto& e : entries) {
    const int mid = y - h / 2;
    if (e.patch) {
      cv::rectangle(canvas_, cv::Rect(x + 8, mid - 10, sample - 16, 20), e.color, cv::FILLED);
      cv::rectangle(canvas_, cv::Rect(x + 8, mid - 10, sample - 16, 20), style_.ink, 1, cv::LINE_AA);
    } else {
      cv::line(canvas_, {x, mid}, {x + sample, mid}, e.color, style_.line_thickness + 1, cv::LINE_AA);
    }
    x += sample + gap;
    draw_text(canvas_, e.label, {x, y}, t);
    x += text_size(e.label, t).width + spacing;
  }
  header_ = y + 18;
}

cv::Rect Figure::panel(int row, int col, int rows, int cols) const {
  const int margin = 16;
  const int w = (canvas_.cols - 2 * margin) / cols;
  const int h = (canvas_.rows - header_ - margin) / rows;
  return {margin + col * w, header_ + row * h, w, h};
}

void Figure::save(const std::filesystem::path& file) const {
  // Fixed compression settings: same image, same bytes.
  const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  if (!cv::imwrite(file.string(), canvas_, params)) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace needlesteer::report
