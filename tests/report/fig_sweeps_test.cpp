// The mismatch and steerability figures (issue 13) on synthetic databases: which variant lands in
// which box (ratios of a model-based and a learned controller, curvature and stiffness panels),
// the CSV equals SQL aggregates of the same file, unfinished trials are counted, and swept
// studies stay out of the pooled Fig. 8/9.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "report/fig_sweeps.hpp"
#include "report/figure_set.hpp"
#include "report_fixture.hpp"
#include "report_test_util.hpp"

namespace needlesteer::report {
namespace {

namespace fs = std::filesystem;
using test::FixtureStudy;
using test::num;

fs::path scratch(const std::string& name) { return test::scratch_dir("ns_sweeps", name); }

// A variant's resolved YAML: the world's E (Pa) and Coulomb mu, the controller's model scales,
// an arc of one curvature (k > 0) or a straight path, and the learned controller's guard.
std::string world(double E, double mu, double e_scale = 1.0, double mu_scale = 1.0, double k = 0.0,
                  bool guarded = false) {
  std::string y =
      "tissue:\n  mesh:\n    source: box\n  material:\n    young_modulus: " + num(E) +
      "\ninsertion:\n  friction_coefficient: " + num(mu) + "\ntrajectory:\n  shape: " +
      (k > 0.0 ? "arc\n  min_curvature: " + num(k) + "\n  max_curvature: " + num(k) : std::string("straight")) +
      "\ncontroller:\n  kind: x\n  internal_model:\n    young_modulus_scale: " + num(e_scale) +
      "\n    friction_scale: " + num(mu_scale) + "\n" + (guarded ? "  guard:\n    enabled: true\n" : "");
  return y;
}

const std::map<std::string, std::string>* row_of(const std::vector<std::map<std::string, std::string>>& rows,
                                                 const std::string& panel, double x, const std::string& controller) {
  for (const auto& r : rows)
    if (r.at(r.count("ratio") ? "ratio" : "young_modulus_pa") == panel && std::abs(std::stod(r.at("x")) - x) < 1e-9 &&
        r.at("controller") == controller)
      return &r;
  return nullptr;
}

double variant_mean_mm(const fs::path& db, const std::string& variant) {
  return 1e3 * test::sql_double(db,
                                "SELECT avg(t.end_tip_error) FROM trial t JOIN variant v ON v.id = t.variant_id "
                                "WHERE t.status = 'done' AND v.name = '" +
                                    variant + "'");
}

TEST(MismatchFigure, RatiosOfModelBasedAndLearnedControllersAndTheCsvIsSql) {
  const fs::path dir = scratch("mismatch");
  FixtureStudy s;
  s.name = "mismatch_gel";
  s.study_yaml = world(15e3, 0.3);  // the base: what the controllers believe
  s.failed_trial = 2;
  s.variants = {
      {"iso E 0.5", "iso-constraint", world(30e3, 0.3, 0.5)},  // believes 15 kPa in a 30 kPa world
      {"iso E 1", "iso-constraint", world(15e3, 0.3)},
      {"iso friction 2", "iso-constraint", world(15e3, 0.15, 1.0, 2.0)},
      {"fcn E 0.5", "fcn", world(30e3, 0.3)},  // trained on the base: 15 / 30
      {"fcn E 1", "fcn", world(15e3, 0.3)},
      {"fcn guarded E 0.5", "fcn", world(30e3, 0.3, 1.0, 1.0, 0.0, true)},  // its own series, not the fcn's box
      {"iso both", "iso-constraint", world(30e3, 0.15, 0.5, 2.0)},          // left out, said why
      {"iso E 0.5 matched", "iso-constraint", world(30e3, 0.3)},            // the 30 kPa world, model = world
  };
  const fs::path db = dir / "mismatch_gel.sqlite";
  test::make_study_db(db, s);
  FigureOptions o;
  o.out_dir = dir / "out";
  const FigureReport rep = make_figures({db}, o);
  ASSERT_TRUE(fs::exists(dir / "out" / "mismatch.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "steerability.png"));
  // A swept study is not pooled into Fig. 8/9 (same controller under other worlds).
  EXPECT_FALSE(fs::exists(dir / "out" / "fig9_end_errors.png"));
  EXPECT_TRUE(std::any_of(rep.messages.begin(), rep.messages.end(), [](const std::string& m) {
    return m.find("iso both: both the stiffness") != std::string::npos;
  }));

  const auto rows = test::read_csv(dir / "out" / "mismatch.csv");
  // E panel: iso 0.5, 1; fcn 0.5, 1; guarded fcn 0.5; matched iso 0.5; friction: iso 1, 2; fcn 1
  ASSERT_EQ(rows.size(), 9u);
  const auto* iso_half = row_of(rows, "young_modulus", 0.5, "iso-constraint");
  const auto* fcn_half = row_of(rows, "young_modulus", 0.5, "fcn");
  const auto* guarded_half = row_of(rows, "young_modulus", 0.5, "fcn-guarded");
  ASSERT_TRUE(guarded_half);
  EXPECT_NEAR(std::stod(guarded_half->at("mean_mm")), variant_mean_mm(db, "fcn guarded E 0.5"), 1e-7);
  EXPECT_EQ(fcn_half->at("n"), std::to_string(s.trials - 1));  // the fcn's box holds its own trials only
  const auto* iso_mu2 = row_of(rows, "friction", 2.0, "iso-constraint");
  ASSERT_TRUE(iso_half && fcn_half && iso_mu2);
  EXPECT_NEAR(std::stod(iso_half->at("mean_mm")), variant_mean_mm(db, "iso E 0.5"), 1e-7);
  EXPECT_NEAR(std::stod(fcn_half->at("mean_mm")), variant_mean_mm(db, "fcn E 0.5"), 1e-7);
  EXPECT_NEAR(std::stod(iso_mu2->at("mean_mm")), variant_mean_mm(db, "iso friction 2"), 1e-7);
  EXPECT_EQ(iso_half->at("n"), std::to_string(s.trials - 1));
  EXPECT_EQ(iso_half->at("not_done"), "1");  // the diverged trial
  // The matched reference sits at its world's ratio as its own series.
  const auto* matched = row_of(rows, "young_modulus", 0.5, "iso-constraint (model = world)");
  ASSERT_TRUE(matched);
  EXPECT_NEAR(std::stod(matched->at("mean_mm")), variant_mean_mm(db, "iso E 0.5 matched"), 1e-7);
  // The base variants sit at 1 in both panels.
  EXPECT_TRUE(row_of(rows, "young_modulus", 1.0, "iso-constraint") && row_of(rows, "friction", 1.0, "iso-constraint"));
  EXPECT_TRUE(row_of(rows, "friction", 1.0, "fcn"));
}

TEST(SteerabilityFigure, PanelsPerStiffnessCategoriesPerCurvature) {
  const fs::path dir = scratch("steer");
  FixtureStudy s;
  s.name = "steerability_gel";
  s.study_yaml = world(15e3, 0.3, 1.0, 1.0, 0.2);
  s.variants = {
      {"iso k0.2 E5", "iso-constraint", world(5e3, 0.3, 1.0, 1.0, 0.2)},
      {"iso k2 E5", "iso-constraint", world(5e3, 0.3, 1.0, 1.0, 2.0)},
      {"iso k0.2 E50", "iso-constraint", world(50e3, 0.3, 1.0, 1.0, 0.2)},
      {"obj k2 E50", "obj-constraint", world(50e3, 0.3, 1.0, 1.0, 2.0)},
      {"fcn k2 E50", "fcn", world(50e3, 0.3, 1.0, 1.0, 2.0)},  // a learned one in another world too
      {"fcn-guarded k2 E50", "fcn", world(50e3, 0.3, 1.0, 1.0, 2.0, true)},
  };
  const fs::path db = dir / "steerability_gel.sqlite";
  test::make_study_db(db, s);
  FigureOptions o;
  o.out_dir = dir / "out";
  o.only = {"steerability", "fig9"};
  make_figures({db}, o);
  ASSERT_TRUE(fs::exists(dir / "out" / "steerability.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "fig9_end_errors.png"));
  const auto rows = test::read_csv(dir / "out" / "steerability.csv");
  ASSERT_EQ(rows.size(), 6u);
  // Panels in increasing E, the CSV in panel then curvature then controller order (fcn first).
  EXPECT_EQ(std::stod(rows[0].at("young_modulus_pa")), 5e3);
  EXPECT_EQ(std::stod(rows[0].at("x")), 0.2);
  EXPECT_EQ(std::stod(rows[1].at("x")), 2.0);
  EXPECT_EQ(std::stod(rows[4].at("young_modulus_pa")), 50e3);
  EXPECT_NEAR(std::stod(rows[4].at("mean_mm")), variant_mean_mm(db, "obj k2 E50"), 1e-7);
  EXPECT_EQ(rows[4].at("controller"), "obj-constraint");
  EXPECT_EQ(rows[3].at("controller"), "fcn");
  EXPECT_EQ(rows[5].at("controller"), "fcn-guarded");  // its own box, after the known kinds
  EXPECT_NEAR(std::stod(rows[5].at("mean_mm")), variant_mean_mm(db, "fcn-guarded k2 E50"), 1e-7);
}

TEST(SweepKind, PlainStudiesAreNotSweeps) {
  const fs::path dir = scratch("plain");
  FixtureStudy s;
  s.study_yaml = world(15e3, 0.3);
  s.variants = {{"obj", "obj-constraint", world(15e3, 0.3)}, {"fcn", "fcn", world(15e3, 0.3)}};
  const fs::path db = dir / "plain.sqlite";
  test::make_study_db(db, s);
  EXPECT_EQ(sweep_kind(RunDatabase(db)), SweepKind::kNone);
  // One arc variant per controller at one curvature (gel_curved draws a range): not a sweep either.
  s.variants = {{"obj", "obj-constraint", world(15e3, 0.3, 1.0, 1.0, 0.5)}};
  test::make_study_db(db, s);
  EXPECT_EQ(sweep_kind(RunDatabase(db)), SweepKind::kNone);
  // A learned controller in another world than the base: a mismatch (its model is the base).
  s.variants = {{"obj", "obj-constraint", world(15e3, 0.3)}, {"fcn-soft", "fcn", world(7.5e3, 0.3)}};
  test::make_study_db(db, s);
  EXPECT_EQ(sweep_kind(RunDatabase(db)), SweepKind::kMismatch);
}

}  // namespace
}  // namespace needlesteer::report
