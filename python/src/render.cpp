#include "render.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <set>
#include <utility>

#include "core/error.hpp"

namespace needlesteer::python {
namespace {

struct Projection {
  int h = 0, v = 2;  // world axes shown horizontally and vertically
  double scale = 1.0, x0 = 0.0, y0 = 0.0;
  int height = 0;
  cv::Point2d operator()(const Vec3& p) const {
    return {(p[h] - x0) * scale, height - (p[v] - y0) * scale};  // image y grows downwards
  }
};

}  // namespace

Image render_trial(const control::InsertionRun& run, const control::InsertionModel& model, const std::string& view,
                   int width, int height) {
  if (view != "xy" && view != "xz" && view != "yz") throw InputError("view", "'" + view + "' is not xy, xz or yz");
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw InputError("render", "width and height must be 16 to 8192 pixels");
  Projection P;
  P.h = view[0] - 'x';
  P.v = view[1] - 'x';
  P.height = height;
  const Eigen::VectorXd& x = run.state().tissue.x;
  const int n = static_cast<int>(x.size() / 3);
  const auto node = [&](int i) { return Vec3(x.segment<3>(3 * i)); };
  // The frame: the tissue and the needle, with a margin.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  const auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (int i = 0; i < n; ++i) grow(node(i));
  for (const Vec3& p : run.state().needle.x) grow(p);
  const double margin = 0.05 * std::max(hi[P.h] - lo[P.h], hi[P.v] - lo[P.v]) + 1e-6;
  const double span_h = hi[P.h] - lo[P.h] + 2 * margin, span_v = hi[P.v] - lo[P.v] + 2 * margin;
  P.scale = std::min(width / span_h, height / span_v);
  P.x0 = lo[P.h] - margin - 0.5 * (width / P.scale - span_h);
  P.y0 = lo[P.v] - margin - 0.5 * (height / P.scale - span_v);

  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));  // RGB order below
  std::set<std::pair<int, int>> edges;
  for (const auto& t : model.scene().mesh().tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges.insert(std::minmax(t[a], t[b]));
  for (const auto& [a, b] : edges) cv::line(img, P(node(a)), P(node(b)), cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  // The trajectory in the tissue as it is now.
  const double length = run.trajectory().length();
  std::vector<cv::Point> path;
  for (int i = 0; i <= 50; ++i) path.push_back(P(run.trajectory().point(length * i / 50.0, x)));
  cv::polylines(img, path, false, cv::Scalar(40, 120, 230), 1, cv::LINE_AA);
  std::vector<cv::Point> needle;
  for (const Vec3& p : run.state().needle.x) needle.push_back(P(p));
  cv::polylines(img, needle, false, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
  const int r = std::max(3, width / 160);
  cv::circle(img, P(run.trajectory().point(length, x)), r + 2, cv::Scalar(220, 30, 30), 2, cv::LINE_AA);
  cv::circle(img, P(run.virtual_target()), r, cv::Scalar(230, 140, 0), cv::FILLED, cv::LINE_AA);
  cv::circle(img, P(run.state().needle.tip()), r - 1, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
  cv::putText(img, "t = " + std::to_string(run.time()).substr(0, 5) + " s", cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX,
              0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.assign(img.data, img.data + static_cast<std::size_t>(width) * height * 3);
  return out;
}

}  // namespace needlesteer::python
