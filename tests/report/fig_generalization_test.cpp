// The generalization figure on a synthetic <cell>+<controller> study: which variant lands in
// which box, the CSV equals SQL over the same file, the guarded column's hand-over share, and the
// study stays out of the pooled Fig. 8/9 and the mismatch figure.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "report/fig_generalization.hpp"
#include "report/figure_set.hpp"
#include "report_fixture.hpp"
#include "report_test_util.hpp"

namespace needlesteer::report {
namespace {

namespace fs = std::filesystem;
using test::FixtureStudy;

TEST(GeneralizationFigure, BoxesPerCellAndControllerWithTheGuardsShare) {
  const fs::path dir = test::scratch_dir("ns_generalization", "basic");
  FixtureStudy s;
  s.name = "generalization_gel";
  s.failed_trial = 1;
  const std::string still = test::box_yaml("none", "straight"), moving = test::box_yaml("sine", "straight");
  s.variants = {{"x1+obj", "obj-constraint", moving},
                {"x1+fcn", "fcn", moving},
                {"x1+fcn-guarded", "fcn", moving},
                {"E8+obj", "obj-constraint", still + "tissue:\n  material:\n    young_modulus: 8000\n"},
                {"E8+fcn", "fcn", still}};
  const fs::path db = dir / "generalization_gel.sqlite";
  test::make_study_db(db, s);
  {
    test::Sqlite raw(db);  // the guarded variant's trials: a tenth of their steps handed over
    raw.exec("UPDATE trial SET handed_over_steps = n_steps / 10 WHERE variant_id = 3");
  }
  FigureOptions o;
  o.out_dir = dir / "out";
  const FigureReport rep = make_figures({db}, o);
  ASSERT_TRUE(fs::exists(dir / "out" / "generalization.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "fig9_end_errors.png"));  // not pooled
  EXPECT_FALSE(fs::exists(dir / "out" / "mismatch.png"));         // its E8 cell is not a mismatch study
  const cv::Mat img = cv::imread((dir / "out" / "generalization.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(test::non_white_fraction(img), 0.1);

  const auto rows = test::read_csv(dir / "out" / "generalization.csv");
  ASSERT_EQ(rows.size(), 2u * 3u);  // cells x controllers (E8 has no guarded variant: an empty box)
  const auto row = [&](const std::string& cell, const std::string& ctl) -> const std::map<std::string, std::string>& {
    for (const auto& r : rows)
      if (r.at("cell") == cell && r.at("controller") == ctl) return r;
    throw std::runtime_error("no row " + cell + " " + ctl);
  };
  for (const std::string v : {"x1+obj", "x1+fcn", "x1+fcn-guarded", "E8+obj", "E8+fcn"}) {
    const std::string cell = v.substr(0, v.find('+')), ctl = v.substr(v.find('+') + 1);
    const double sql = 1e3 * test::sql_double(db,
                                              "SELECT avg(t.end_tip_error) FROM trial t JOIN variant v ON v.id = "
                                              "t.variant_id WHERE t.status = 'done' AND v.name = '" +
                                                  v + "'");
    EXPECT_NEAR(std::stod(row(cell, ctl).at("end_error_mean_mm")), sql, 1e-9 * sql) << v;
    EXPECT_EQ(row(cell, ctl).at("not_done"), "1") << v;  // the diverged trial
  }
  const double share =
      test::sql_double(db, "SELECT 1.0 * sum(handed_over_steps) / sum(n_steps) FROM trial WHERE variant_id = 3");
  EXPECT_NEAR(std::stod(row("x1", "fcn-guarded").at("handed_over_share")), share, 1e-9);
  EXPECT_GT(share, 0.05);
  EXPECT_EQ(row("x1", "fcn").at("handed_over_share"), "");  // unguarded: no share
  EXPECT_EQ(row("E8", "fcn-guarded").at("done"), "0");      // the missing pair
  EXPECT_EQ(row("E8", "fcn-guarded").at("end_error_mean_mm"), "");
}

// A guarded fcn (controller.guard.enabled in its resolved study) is its own series in Fig. 8,
// beside the unguarded fcn, with the share of its trials handed over at each time in the CSV and
// dots on its line there.
TEST(GuardedSeries, Fig8KeepsTheGuardedFcnApartAndCarriesItsHandOverShare) {
  const fs::path dir = test::scratch_dir("ns_generalization", "fig8");
  FixtureStudy s;
  s.name = "gel_straight";
  s.short_every = 0;
  const std::string gel = test::box_yaml("none", "straight");
  s.variants = {{"fcn", "fcn", gel}, {"fcn-guarded", "fcn", gel + "  guard:\n    enabled: true\n"}};
  const fs::path db = dir / "gel_straight.sqlite";
  test::make_study_db(db, s);
  {
    test::Sqlite raw(db);  // the guarded trials: the fallback from t = 5 s on (stored steps every 0.1 s)
    raw.exec("UPDATE step SET handed_over = (t >= 5.0) WHERE trial_id IN (SELECT id FROM trial WHERE variant_id = 2)");
  }
  FigureOptions o;
  o.out_dir = dir / "out";
  o.only = {"fig8"};
  make_figures({db}, o);
  const auto rows = test::read_csv(dir / "out" / "fig8_error_vs_time.csv");
  int early = 0, late = 0, plain = 0;
  for (const auto& r : rows) {
    const double t = std::stod(r.at("t_s"));
    if (r.at("controller") == "fcn") {
      EXPECT_EQ(r.at("handed_over_share"), "");  // no guard
      ++plain;
    } else {
      ASSERT_EQ(r.at("controller"), "fcn-guarded");
      const double share = std::stod(r.at("handed_over_share"));
      if (t < 4.95) {
        EXPECT_EQ(share, 0.0) << t;
        ++early;
      } else if (t > 5.05) {
        EXPECT_EQ(share, 1.0) << t;
        ++late;
      }
    }
  }
  EXPECT_GT(early, 40);
  EXPECT_GT(late, 40);
  EXPECT_GT(plain, 90);
}

}  // namespace
}  // namespace needlesteer::report
