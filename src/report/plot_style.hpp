#pragma once
#include "core/layers.hpp"
// Look of every figure: the Okabe-Ito colour-blind-safe palette (Okabe & Ito 2008, as in
// Wong, Nature Methods 8:441, 2011), Hershey font sizes legible at 1600 px wide, line widths.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace needlesteer::report {

/// BGR colours (OpenCV order) of the Okabe-Ito palette.
namespace okabe_ito {
inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kOrange{0, 159, 230};
inline const cv::Scalar kSkyBlue{233, 180, 86};
inline const cv::Scalar kBluishGreen{115, 158, 0};
inline const cv::Scalar kYellow{66, 228, 240};
inline const cv::Scalar kBlue{178, 114, 0};
inline const cv::Scalar kVermillion{0, 94, 213};
inline const cv::Scalar kReddishPurple{167, 121, 204};
}  // namespace okabe_ito

/// The i-th series colour: strong hues first, yellow (weak on white) and black last.
inline cv::Scalar series_color(int i) {
  static const cv::Scalar kOrder[] = {okabe_ito::kBlue,   okabe_ito::kVermillion,    okabe_ito::kBluishGreen,
                                      okabe_ito::kOrange, okabe_ito::kReddishPurple, okabe_ito::kSkyBlue,
                                      okabe_ito::kBlack,  okabe_ito::kYellow};
  return kOrder[static_cast<unsigned>(i) % 8u];
}

struct PlotStyle {
  int font = cv::FONT_HERSHEY_DUPLEX;
  double title_scale = 1.25;  // figure title
  double panel_scale = 0.95;  // panel titles
  double label_scale = 0.85;  // axis labels, legend
  double tick_scale = 0.72;   // tick numbers
  int text_thickness = 1;
  int title_thickness = 2;
  int line_thickness = 3;  // data lines (px)
  int axis_thickness = 2;
  double band_alpha = 0.22;  // opacity of the spread bands
  cv::Scalar ink{40, 40, 40};
  cv::Scalar grid{228, 228, 228};
  cv::Scalar white{255, 255, 255};
};

inline const PlotStyle& default_style() {
  static const PlotStyle s;
  return s;
}

}  // namespace needlesteer::report
