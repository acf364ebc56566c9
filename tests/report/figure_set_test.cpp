// `needlesteer figures` on synthetic databases: the CSVs equal SQL aggregates on the same file,
// the images have the expected size and are not blank, output is deterministic, and absent
// inputs give clear messages while the other figures are still drawn.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "report/figure_set.hpp"
#include "report/plot_style.hpp"
#include "report_fixture.hpp"
#include "report_test_util.hpp"

namespace needlesteer::report {
namespace {

namespace fs = std::filesystem;
using test::box_yaml;
using test::FixtureStudy;
using test::sql_double;

fs::path scratch(const std::string& name) { return test::scratch_dir("ns_report", name); }

FixtureStudy gel(const std::string& name, const std::string& waveform, const std::string& shape) {
  FixtureStudy s;
  s.name = name;
  const std::string y = box_yaml(waveform, shape);
  s.variants = {{"obj", "obj-constraint", y}, {"iso", "iso-constraint", y}, {"fcn", "fcn", y}};
  s.failed_trial = 1;
  return s;
}

bool has_message(const FigureReport& r, const std::string& part) {
  return std::any_of(r.messages.begin(), r.messages.end(),
                     [&](const std::string& m) { return m.find(part) != std::string::npos; });
}

class FigureSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch("set"));
    straight_ = *dir_ / "gel_straight.sqlite";
    curved_ = *dir_ / "gel_curved.sqlite";
    test::make_study_db(straight_, gel("gel_straight", "none", "straight"));
    FixtureStudy c = gel("gel_curved", "none", "arc");
    c.timings = false;  // Table II must fall back to the step series
    c.offset = 0.5;
    test::make_study_db(curved_, c);
    FigureOptions o;
    o.out_dir = *dir_ / "out";
    report_ = new FigureReport(make_figures({straight_, curved_}, o));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete dir_;
  }
  static fs::path out(const char* f) { return *dir_ / "out" / f; }
  static inline fs::path* dir_ = nullptr;
  static inline fs::path straight_, curved_;
  static inline FigureReport* report_ = nullptr;
};

TEST_F(FigureSet, DrawsWhatIsPresentAndSaysWhatIsAbsent) {
  EXPECT_EQ(report_->drawn, 3);  // fig8, fig9, table2; fig11 and table1 are absent
  for (const char* f : {"fig8_error_vs_time.png", "fig8_error_vs_time.csv", "fig9_end_errors.png",
                        "fig9_end_errors.csv", "table2_timings.md", "table2_timings.csv"})
    EXPECT_TRUE(fs::exists(out(f))) << f;
  EXPECT_FALSE(fs::exists(out("fig11_liver.png")));
  EXPECT_TRUE(has_message(*report_, "fig11: absent"));
  EXPECT_TRUE(has_message(*report_, "table1: absent: the training_run tables hold no rows"));
}

// Table I: one row per finished (or imported) training run, labelled by scenario and model name;
// an interrupted run is not a result.
TEST(FigureTable1, ListsFinishedTrainingRunsOnly) {
  const fs::path dir = scratch("table1");
  const fs::path db = dir / "dataset_gel.sqlite";
  test::make_study_db(db, gel("dataset_gel", "none", "straight"));
  {
    test::Sqlite s(db);
    const std::string cols =
        "INSERT INTO training_run(name,scenario,source_path,yaml,resolved_yaml,architecture,datasets_json,"
        "program_version,git_revision,host,threads,seed,n_train,n_validation,n_test,trials_train,trials_validation,"
        "trials_test,initial_loss,final_loss,best_epoch,status,started_at) VALUES ";
    const std::string rest = ",'s.yaml','','','fcn','[]','0.1.0','test','host',1,1,7,2,2,3,1,1,";
    s.exec(cols + "('gel_fcn','Deformable gel'" + rest + "0.952,0.462,15,'done','2026-01-01T00:00:00Z')");
    s.exec(cols + "('gel_fcn_dagger1','Deformable gel (relabelled)'" + rest +
           "0.98,0.45,1,'interrupted','2026-01-01T00:00:00Z')");
    s.exec(cols + "('gel_fcn_dagger1','Deformable gel (relabelled)'" + rest +
           "0.97974,0.41,9,'done','2026-01-01T00:00:00Z')");
  }
  FigureOptions o;
  o.out_dir = dir / "out";
  o.only = {"table1"};
  const FigureReport r = make_figures({db}, o);
  EXPECT_EQ(r.drawn, 1);
  const auto rows = test::read_csv(dir / "out" / "table1_training.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("Scenario"), "Deformable gel");
  EXPECT_EQ(rows[0].at("Model"), "gel_fcn");
  EXPECT_EQ(rows[1].at("Model"), "gel_fcn_dagger1");
  EXPECT_EQ(rows[1].at("Best Epoch"), "9");
}

TEST_F(FigureSet, ErrorVsTimeCsvEqualsSqlAggregates) {
  const auto rows = test::read_csv(out("fig8_error_vs_time.csv"));
  ASSERT_GT(rows.size(), 500u);  // 2 scenarios x 3 controllers x 101 times
  int checked = 0, short_checked = 0;
  for (size_t i = 0; i < rows.size(); i += 7) {
    const auto& r = rows[i];
    const fs::path db = r.at("scenario") == "static straight" ? straight_ : curved_;
    const std::string where =
        " FROM step s JOIN trial tr ON tr.id = s.trial_id JOIN variant v ON v.id = tr.variant_id "
        "WHERE tr.status = 'done' AND v.controller = '" +
        r.at("controller") + "' AND abs(s.t - " + r.at("t_s") + ") < 1e-9";
    const double n = sql_double(db, "SELECT COUNT(*)" + where);
    ASSERT_EQ(std::stoi(r.at("n")), static_cast<int>(n)) << r.at("t_s");
    const double mean = sql_double(db, "SELECT AVG(s.tip_error) * 1e3" + where);
    const double sd = sql_double(db,
                                 "SELECT sqrt((SUM(s.tip_error * s.tip_error) - COUNT(*) * AVG(s.tip_error) * "
                                 "AVG(s.tip_error)) / (COUNT(*) - 1)) * 1e3" +
                                     where);
    const double ang = sql_double(db, "SELECT AVG(s.theta1)" + where);
    ASSERT_GT(mean, 0.05);  // non-trivial: errors of a tenth of a millimetre and more
    EXPECT_NEAR(std::stod(r.at("distance_mean_mm")), mean, 1e-8 * mean);
    EXPECT_NEAR(std::stod(r.at("distance_sd_mm")), sd, 1e-6 * mean);
    EXPECT_NEAR(std::stod(r.at("angle_mean_rad")), ang, 1e-8 * ang);
    ++checked;
    short_checked += n < 4;  // past the end of the short trials fewer trials count
  }
  EXPECT_GT(checked, 70);
  EXPECT_GT(short_checked, 3);
}

TEST_F(FigureSet, EndErrorCsvEqualsSqlAggregates) {
  const auto rows = test::read_csv(out("fig9_end_errors.csv"));
  ASSERT_EQ(rows.size(), 12u);  // 2 scenarios x 3 controllers x 2 metrics
  for (const auto& r : rows) {
    const fs::path db = r.at("scenario") == "static straight" ? straight_ : curved_;
    const std::string col = r.at("metric") == "distance" ? "tr.end_tip_error * 1e3" : "tr.end_theta1";
    const std::string from =
        " FROM trial tr JOIN variant v ON v.id = tr.variant_id WHERE tr.status = 'done' AND "
        "v.controller = '" +
        r.at("controller") + "'";
    const int n = static_cast<int>(sql_double(db, "SELECT COUNT(*)" + from));
    ASSERT_EQ(n, 4);  // 5 trials, one diverged
    EXPECT_EQ(std::stoi(r.at("n")), n);
    const double mean = sql_double(db, "SELECT AVG(" + col + ")" + from);
    ASSERT_GT(mean, 0.0);
    EXPECT_NEAR(std::stod(r.at("mean")), mean, 1e-8 * mean);
    EXPECT_NEAR(std::stod(r.at("min")), sql_double(db, "SELECT MIN(" + col + ")" + from), 1e-8 * mean);
    EXPECT_NEAR(std::stod(r.at("max")), sql_double(db, "SELECT MAX(" + col + ")" + from), 1e-8 * mean);
    // Even n: the median is the mean of the two middle values.
    const double median = sql_double(db, "SELECT AVG(x) FROM (SELECT " + col + " AS x" + from +
                                             " ORDER BY x LIMIT 2 OFFSET " + std::to_string(n / 2 - 1) + ")");
    EXPECT_NEAR(std::stod(r.at("median")), median, 1e-8 * mean);
  }
}

TEST_F(FigureSet, TimingCsvEqualsSqlAggregates) {
  const auto rows = test::read_csv(out("table2_timings.csv"));
  ASSERT_EQ(rows.size(), 9u);  // 3 controllers x MM, Inv, FE
  for (const auto& r : rows) {
    if (r.at("phase") != "MM") continue;
    // The straight study stores trial.end_mm_ms; the curved one only steps: the median of the
    // last 10% of steps; mm_ms = 2 + 0.02 i is linear in the step, so that median is the mean.
    const std::string from =
        " FROM trial tr JOIN variant v ON v.id = tr.variant_id WHERE tr.status = 'done' "
        "AND v.controller = '" +
        r.at("controller") + "'";
    const double sum_straight = sql_double(straight_, "SELECT SUM(tr.end_mm_ms)" + from);
    const double sum_curved = sql_double(
        curved_,
        "WITH ranked AS (SELECT trial_id, mm_ms, ROW_NUMBER() OVER (PARTITION BY trial_id ORDER BY step DESC) "
        "AS rk, COUNT(*) OVER (PARTITION BY trial_id) AS cnt FROM step), tail AS (SELECT trial_id, "
        "AVG(mm_ms) AS m FROM ranked WHERE rk <= MAX(1, cnt / 10) GROUP BY trial_id) "
        "SELECT SUM(tail.m) FROM tail JOIN trial tr ON tr.id = tail.trial_id JOIN variant v ON "
        "v.id = tr.variant_id WHERE tr.status = 'done' AND v.controller = '" +
            r.at("controller") + "'");
    EXPECT_EQ(std::stoi(r.at("trials")), 8);
    const double expect = (sum_straight + sum_curved) / 8.0;
    ASSERT_GT(expect, 1.0);
    EXPECT_NEAR(std::stod(r.at("time_ms")), expect, 1e-8 * expect);
  }
  double share = 0.0;
  for (const auto& r : rows)
    if (r.at("controller") == "fcn") share += std::stod(r.at("share_pct"));
  EXPECT_NEAR(share, 100.0, 1e-6);
  const std::string md = test::read_bytes(out("table2_timings.md"));
  EXPECT_NE(md.find("| Iso-constraint: MM |"), std::string::npos);
}

TEST_F(FigureSet, ImagesHaveExpectedSizeAndAreNotBlank) {
  const std::vector<cv::Vec3b> palette = {{178, 114, 0}, {0, 94, 213}, {115, 158, 0}};  // blue, vermillion, green
  for (const char* f : {"fig8_error_vs_time.png", "fig9_end_errors.png"}) {
    const cv::Mat img = cv::imread(out(f).string());
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_GE(img.cols, 1600);
    EXPECT_GE(img.rows, 900);
    const double ink = test::non_white_fraction(img);
    EXPECT_GT(ink, 0.02) << f;
    EXPECT_LT(ink, 0.6) << f;
    EXPECT_EQ(test::colours_present(img, palette), 3) << f;  // one colour per controller
  }
}

TEST_F(FigureSet, SameDatabasesGiveSameBytes) {
  FigureOptions o;
  o.out_dir = *dir_ / "again";
  make_figures({straight_, curved_}, o);
  for (const char* f :
       {"fig8_error_vs_time.png", "fig8_error_vs_time.csv", "fig9_end_errors.png", "table2_timings.md"}) {
    const std::string a = test::read_bytes(out(f)), b = test::read_bytes(*dir_ / "again" / f);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << f;
  }
}

TEST_F(FigureSet, OnlyDrawsTheNamedFigures) {
  FigureOptions o;
  o.out_dir = *dir_ / "only";
  o.only = {"fig9"};
  const auto r = make_figures({straight_}, o);
  EXPECT_EQ(r.drawn, 1);
  EXPECT_TRUE(fs::exists(*dir_ / "only" / "fig9_end_errors.png"));
  EXPECT_FALSE(fs::exists(*dir_ / "only" / "fig8_error_vs_time.png"));
  o.only = {"fig10"};
  EXPECT_THROW(make_figures({straight_}, o), InputError);
}

TEST(FigureMessages, EmptyAndUnfinishedDatabasesAreReported) {
  const fs::path d = scratch("messages");
  test::make_empty_db(d / "empty.sqlite");
  FixtureStudy pending = gel("gel_pending", "none", "straight");
  pending.status = "pending";
  pending.failed_trial = -1;
  test::make_study_db(d / "pending.sqlite", pending);
  FigureOptions o;
  o.out_dir = d / "out";
  const auto r = make_figures({d / "empty.sqlite", d / "pending.sqlite", d / "missing.sqlite"}, o);
  EXPECT_EQ(r.drawn, 0);
  EXPECT_TRUE(has_message(r, "empty.sqlite: empty database"));
  EXPECT_TRUE(has_message(r, "'gel_pending' has no finished trials (15 pending)"));
  EXPECT_TRUE(has_message(r, "missing.sqlite: no such database file"));
  EXPECT_TRUE(has_message(r, "fig8: absent"));
  EXPECT_TRUE(r.written.empty());
}

TEST(FigureMessages, ForeignFileIsRefused) {
  const fs::path d = scratch("foreign");
  {
    test::Sqlite db(d / "other.sqlite");
    db.exec("CREATE TABLE t(x); INSERT INTO t VALUES (1)");
  }
  FigureOptions o;
  o.out_dir = d / "out";
  const auto r = make_figures({d / "other.sqlite"}, o);
  EXPECT_EQ(r.drawn, 0);
  EXPECT_TRUE(has_message(r, "not a needlesteer results database"));
}

TEST(FigureLiver, LiverRunsGiveFig11AndDatabasesCombineByController) {
  const fs::path d = scratch("liver");
  FixtureStudy liver;
  liver.name = "liver_respiration";
  const std::string y = box_yaml("lujan", "straight", "gmsh");
  liver.variants = {{"iso", "iso-constraint", y}, {"rfcn", "rfcn", y}};
  liver.trials = 3;
  test::make_study_db(d / "liver.sqlite", liver);
  // A second shard-like study of the same scenario: its iso trials join the same series.
  FixtureStudy more = liver;
  more.name = "liver_more";
  more.variants = {{"iso_b", "iso-constraint", y}};
  test::make_study_db(d / "liver_more.sqlite", more);
  FigureOptions o;
  o.out_dir = d / "out";
  const auto r = make_figures({d / "liver.sqlite", d / "liver_more.sqlite"}, o);
  EXPECT_TRUE(fs::exists(d / "out" / "fig11_liver.png"));
  EXPECT_TRUE(has_message(r, "fig8: absent"));
  const auto rows = test::read_csv(d / "out" / "fig11_liver.csv");
  ASSERT_FALSE(rows.empty());
  int iso_n0 = 0;
  for (const auto& row : rows)
    if (row.at("controller") == "iso-constraint" && row.at("t_s") == "0") iso_n0 = std::stoi(row.at("n"));
  EXPECT_EQ(iso_n0, 6);  // 3 trials from each database
  const cv::Mat img = cv::imread((d / "out" / "fig11_liver.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_GT(test::non_white_fraction(img), 0.02);
}

}  // namespace
}  // namespace needlesteer::report
