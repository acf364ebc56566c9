// Units of the report layer: nice ticks, interpolation and statistics, scenario classification.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "report/fig_error_time.hpp"
#include "report/figure_inputs.hpp"
#include "report/nice_ticks.hpp"
#include "report/plot_axes.hpp"
#include "report/scenario.hpp"
#include "report/series_stats.hpp"
#include "report_fixture.hpp"

namespace needlesteer::report {
namespace {

TEST(NiceTicks, CoverRangeWithRoundSteps) {
  const Ticks t = nice_ticks(0.0, 0.87, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_DOUBLE_EQ(t.lo, 0.0);
  EXPECT_NEAR(t.hi, 1.0, 1e-12);
  EXPECT_EQ(t.values.size(), 6u);
  EXPECT_EQ(t.decimals, 1);
  EXPECT_EQ(format_tick(t.values[3], t.decimals), "0.6");
  const Ticks big = nice_ticks(3.0, 47.0, 6);
  EXPECT_DOUBLE_EQ(big.step, 10.0);
  EXPECT_EQ(big.decimals, 0);
  EXPECT_EQ(format_tick(-0.0001, 2), "0.00");
  const Ticks flat = nice_ticks(2.0, 2.0);  // degenerate range is widened
  EXPECT_LT(flat.lo, 2.0);
  EXPECT_GT(flat.hi, 2.0);
}

TEST(NiceTicks, DecadeTicksCoverThePositiveRange) {
  const Ticks t = decade_ticks(0.013, 2.7);
  EXPECT_DOUBLE_EQ(t.lo, 0.01);
  EXPECT_DOUBLE_EQ(t.hi, 10.0);
  ASSERT_EQ(t.values.size(), 4u);
  EXPECT_DOUBLE_EQ(t.values[1], 0.1);
  EXPECT_EQ(t.decimals, 2);
  EXPECT_EQ(decade_ticks(0.5, 0.5).values.size(), 2u);  // one decade at least
}

TEST(PlotAxes, LogAxisMapsDecadesToEqualHeights) {
  cv::Mat canvas(400, 600, CV_8UC3);
  Axes ax(canvas, cv::Rect(0, 0, 600, 400));
  ax.set_x(nice_ticks(0.0, 1.0));
  ax.set_y_log(decade_ticks(0.01, 10.0));
  const double bottom = ax.to_px(0, 0.01).y, top = ax.to_px(0, 10.0).y;
  EXPECT_LT(top, bottom);
  EXPECT_NEAR(ax.to_px(0, 0.1).y - ax.to_px(0, 1.0).y, (bottom - top) / 3, 1e-9);
  EXPECT_DOUBLE_EQ(ax.to_px(0, 0.0).y, bottom);  // zero (no log) sits on the axis' bottom
  EXPECT_TRUE(std::isnan(ax.to_px(0, std::nan("")).y));
  ax.set_y(nice_ticks(0.0, 10.0));  // back to linear
  EXPECT_NEAR(ax.to_px(0, 5.0).y, (ax.to_px(0, 0.0).y + ax.to_px(0, 10.0).y) / 2, 1e-9);
}

TEST(ErrorTimeFigure, LogAxisOnlyWhenControllersDifferByAnOrderOfMagnitude) {
  EXPECT_TRUE(uses_log_axis({3.0, 0.05, 0.02}));  // open-loop's millimetres against hundredths
  EXPECT_FALSE(uses_log_axis({0.19, 0.05, 0.02}));
  EXPECT_FALSE(uses_log_axis({0.0, 0.02}));  // a zero level has no decade
  EXPECT_FALSE(uses_log_axis({}));
}

TEST(FigureTitles, CountTrialsPerController) {
  SeriesGroup fcn{ScenarioKind::kStaticStraight, "fcn", std::vector<TrialRef>(4)};
  SeriesGroup iso{ScenarioKind::kStaticStraight, "iso-constraint", std::vector<TrialRef>(4)};
  SeriesGroup iso_curved{ScenarioKind::kStaticStraight, "iso-constraint", std::vector<TrialRef>(2)};
  EXPECT_EQ(trial_count_label({&fcn, &iso}), "4 finished trials x 2 controllers");
  EXPECT_EQ(trial_count_label({&fcn}), "4 finished trials x 1 controller");
  EXPECT_EQ(trial_count_label({&fcn, &iso, &iso_curved}), "10 finished trials: fcn 4, iso-constraint 6");
}

TEST(SeriesStats, InterpolateIsLinearAndNaNOutside) {
  const std::vector<double> t{0.0, 1.0, 3.0}, y{0.0, 2.0, 0.0};
  EXPECT_DOUBLE_EQ(interpolate(t, y, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(interpolate(t, y, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(interpolate(t, y, 3.0), 0.0);
  EXPECT_TRUE(std::isnan(interpolate(t, y, 3.01)));
  EXPECT_TRUE(std::isnan(interpolate(t, y, -0.01)));
}

TEST(SeriesStats, MeanSpreadAndQuantilesMatchHandValues) {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0, NAN};
  const MeanSpread m = mean_spread(v);
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.sd, std::sqrt(5.0 / 3.0), 1e-12);  // sample sd of 1..4
  const BoxStats b = box_stats({1.0, 2.0, 3.0, 4.0, 100.0});
  EXPECT_DOUBLE_EQ(b.median, 3.0);
  EXPECT_DOUBLE_EQ(b.q1, 2.0);
  EXPECT_DOUBLE_EQ(b.q3, 4.0);
  EXPECT_DOUBLE_EQ(b.whisker_hi, 4.0);  // 100 is beyond 4 + 1.5 * 2
  ASSERT_EQ(b.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(b.outliers[0], 100.0);
  const std::vector<double> g = time_grid(10.0, 0.1);
  EXPECT_EQ(g.size(), 101u);
  EXPECT_DOUBLE_EQ(g[80], 8.0);
}

TEST(Scenario, ClassifiedFromResolvedYaml) {
  using test::box_yaml;
  EXPECT_EQ(classify_scenario(box_yaml("none", "straight"), "s").kind, ScenarioKind::kStaticStraight);
  EXPECT_EQ(classify_scenario(box_yaml("none", "arc"), "s").kind, ScenarioKind::kStaticCurved);
  EXPECT_EQ(classify_scenario(box_yaml("sine", "straight"), "s").kind, ScenarioKind::kMovingStraight);
  EXPECT_EQ(classify_scenario(box_yaml("lujan", "straight", "gmsh"), "s").kind, ScenarioKind::kLiver);
  const ScenarioInfo box = classify_scenario(box_yaml("none", "straight"), "s");
  EXPECT_TRUE(box.has_box);
  EXPECT_DOUBLE_EQ(box.box_size.x(), 0.12);
  EXPECT_DOUBLE_EQ(box.box_origin.y(), -0.04);
  // Without the keys, the study name decides; units in strings are converted.
  EXPECT_EQ(classify_scenario("controller: {kind: fcn}\n", "gel_curved").kind, ScenarioKind::kStaticCurved);
  EXPECT_EQ(classify_scenario("controller: {kind: fcn}\n", "gel_moving").kind, ScenarioKind::kMovingStraight);
  EXPECT_DOUBLE_EQ(classify_scenario("tissue: {mesh: {size: [\"12 cm\", 0.08, 0.08]}}\n", "s").box_size.x(), 0.12);
  EXPECT_THROW(classify_scenario("tissue: [unclosed", "s"), InputError);
}

}  // namespace
}  // namespace needlesteer::report
