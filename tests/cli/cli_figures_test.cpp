// End-to-end: figures and the insertion view drawn from a database made by a real (small)
// study, not a synthetic fixture.
#include <gtest/gtest.h>
#include "test_namespaces.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "cli_run.hpp"

namespace needlesteer::testing {
namespace {

/// Fraction of pixels that are not (near) white.
double ink_fraction(const cv::Mat& bgr) {
  int ink = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++ink;
    }
  return static_cast<double>(ink) / (bgr.rows * bgr.cols);
}

TEST(CliFigures, DrawsFiguresAndRenderFromARealStudy) {
  CliScratch dir("figures");
  const std::string db = cat({"'", (dir / "smoke.sqlite").string(), "'"});
  const std::string study = cat({"'", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml'"});
  auto r = run_cli(cat({"study ", study, " --trials 2 --quiet --set record.shape_every=25 --db ", db}), dir.path());
  ASSERT_EQ(r.code, 0) << r.err;

  const auto out = dir / "fig";
  r = run_cli(cat({"figures ", db, " --out '", out.string(), "'"}), dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"fig8_error_vs_time", "fig9_end_errors"}) {
    EXPECT_TRUE(std::filesystem::exists(out / cat({name, ".csv"}))) << name;
    const cv::Mat img = cv::imread((out / cat({name, ".png"})).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_GE(img.cols, 800) << name;
    const double ink = ink_fraction(img);
    EXPECT_GT(ink, 0.01) << name << ": blank image";
    EXPECT_LT(ink, 0.6) << name << ": image mostly filled";
  }
  EXPECT_TRUE(std::filesystem::exists(out / "table2_timings.md"));
  EXPECT_NE(r.err.find("fig11"), std::string::npos) << "absent liver figure is reported: " << r.err;

  const auto view = dir / "render.png";
  r = run_cli(cat({"render ", db, " --trial 0 --out '", view.string(), "'"}), dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat img = cv::imread(view.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(ink_fraction(img), 0.01);
}

}  // namespace
}  // namespace needlesteer::testing
