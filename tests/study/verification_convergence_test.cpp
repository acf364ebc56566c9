// The mesh-convergence verify group (issue 28) without its ten insertions: its rows from the
// measurements recorded on docs/results/2026-12-25-convergence-force-window.md pass, and each row with a
// recorded reference fails when that reference moves by 1% either way (so a loosened tolerance
// fails here); the measurement of a step series; the compiled-in study is the file, and a text
// study cannot inherit.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <filesystem>

#include "needlesteer/convergence_study_text.hpp"
#include "study/study_test_util.hpp"
#include "study/verification_convergence.hpp"

namespace needlesteer::study {
namespace {

const std::filesystem::path kSource = NEEDLESTEER_SOURCE_DIR;

// The two finest meshes of each controller as `needlesteer study studies/convergence_gel.yaml`
// stored them on 2026-12-25 (docs/results/2026-12-25-convergence-force-window.md; mm and N): tip at 10 cm (x, y, z),
// base force at 5 and 10 cm.
struct Measured {
  const char* controller;
  int tets;
  double tip_mm[3];
  double force[2];
};
constexpr Measured kMeasured[] = {
    {"open-loop", 15000, {101.0350773, 7.040375649, -0.06436708427}, {0.3617814342, 0.4202179597}},
    {"open-loop", 25920, {101.2400525, 6.976973851, -0.06243238237}, {0.3618990165, 0.4243920887}},
    {"iso-constraint", 15000, {101.1045216, 7.264651568, -0.07478622655}, {0.3662778069, 0.4560962398}},
    {"iso-constraint", 25920, {101.2235495, 7.36229429, -0.06050803328}, {0.3787847785, 0.4501853614}},
};

std::vector<ConvergenceRun> recorded_runs() {
  std::vector<ConvergenceRun> runs;
  for (const Measured& m : kMeasured) {
    ConvergenceRun r;
    r.controller = m.controller;
    r.variant = std::string(m.controller) + "-" + std::to_string(m.tets);
    r.tets = m.tets;
    r.status = "done";
    r.at[1].tip = 1e-3 * Vec3(m.tip_mm[0], m.tip_mm[1], m.tip_mm[2]);
    r.at[1].step = 5000;
    r.at[0].step = 2500;
    r.at[0].tip = r.at[1].tip / 2;
    r.at[0].force = m.force[0];
    r.at[1].force = m.force[1];
    runs.push_back(r);
  }
  return runs;
}

std::string failing(const VerificationTable& rows) {
  std::string out;
  for (const auto& r : rows)
    if (!r.pass()) out += r.name + " (" + std::to_string(r.computed) + " vs " + std::to_string(r.reference) + ")\n";
  return out;
}

// Every row passes on the recorded measurements. iso-constraint's tip at 10 cm is 0.099 mm apart
// on the two finest meshes (0.098 mm in y, 0.014 mm in z): under the physics' 0.1 mm and its
// round-off floor of 0.25 mm (the results page); 0.26 mm would fail.
TEST(ConvergenceRows, RecordedMeasurementsPass) {
  const VerificationTable rows = rows_from(recorded_runs());
  ASSERT_EQ(rows.size(), 12u);  // per controller: tip apart, force 5 and 10 cm apart, 3 recorded
  EXPECT_EQ(failing(rows), "");
  EXPECT_NEAR(rows[6].computed, 0.0987, 1e-4);
  EXPECT_DOUBLE_EQ(rows[0].tolerance, 0.1);   // open-loop: the physics' bound
  EXPECT_DOUBLE_EQ(rows[6].tolerance, 0.25);  // iso-constraint: its round-off floor
  for (const auto& r : rows) EXPECT_TRUE(r.name.starts_with("convergence: ")) << r.name;
  EXPECT_NE(rows[0].name.find("open-loop"), std::string::npos) << rows[0].name;
  EXPECT_NE(rows[0].name.find("25920 vs 15000 tets"), std::string::npos) << rows[0].name;
  EXPECT_NE(rows[0].name.find("mm"), std::string::npos) << rows[0].name;
  EXPECT_NE(rows[6].name.find("iso-constraint"), std::string::npos) << rows[6].name;
  auto runs = recorded_runs();
  runs[2].at[1].tip = runs[3].at[1].tip + Vec3(0.0, 0.26e-3, 0.0);  // iso-constraint, 15000 tets
  EXPECT_FALSE(rows_from(runs)[6].pass());
}

TEST(ConvergenceRows, EachRecordedReferenceFailsOnAOnePercentChange) {
  const VerificationTable rows = rows_from(recorded_runs());
  int recorded = 0;
  for (const auto& row : rows) {
    if (row.reference == 0) continue;
    ++recorded;
    for (double factor : {1.01, 0.99}) {
      VerificationRow scaled = row;
      scaled.reference *= factor;
      EXPECT_FALSE(scaled.pass()) << row.name << " x " << factor << ": tolerance " << row.tolerance;
    }
    EXPECT_LT(row.tolerance, 0.01) << row.name;
  }
  EXPECT_EQ(recorded, 6);  // tip y, force at 5 and 10 cm, per controller
}

TEST(ConvergenceRows, TheFinestTwoMeshesMustAgreeWithinTheIssuesBounds) {
  auto runs = recorded_runs();
  ConvergenceRun& second = runs[0];  // open-loop, 15000 tets
  const VerificationTable ok = rows_from(runs);
  // 0.1 mm apart laterally fails (the row's bound), as a force 5% off the finest does.
  second.at[1].tip = runs[1].at[1].tip + Vec3(5e-3, 0.08e-3, 0.061e-3);
  EXPECT_FALSE(rows_from(runs)[0].pass());
  second.at[1].tip = runs[1].at[1].tip + Vec3(5e-3, 0.07e-3, 0.07e-3);  // 0.099 mm: the axial x has no row
  EXPECT_TRUE(rows_from(runs)[0].pass()) << rows_from(runs)[0].computed;
  second.at[0].force = runs[1].at[0].force * 1.051;
  EXPECT_FALSE(rows_from(runs)[1].pass());
  second.at[0].force = runs[1].at[0].force * 1.049;
  EXPECT_TRUE(rows_from(runs)[1].pass());
  // A run that did not finish, or never reached 10 cm, fails its rows.
  runs = recorded_runs();
  runs[0].status = "failed";
  EXPECT_FALSE(rows_from(runs)[0].pass());
  EXPECT_TRUE(rows_from(runs)[3].pass());  // the finest's recorded rows do not need the other run
  runs = recorded_runs();
  runs[1].at[1] = DepthMeasurement{};
  EXPECT_FALSE(rows_from(runs)[0].pass());
  EXPECT_FALSE(rows_from(runs)[3].pass());
  // One mesh alone is no comparison.
  runs = recorded_runs();
  runs.erase(runs.begin());
  EXPECT_FALSE(rows_from(runs)[0].pass());
}

TEST(ConvergenceRows, MeasureAtDepthTakesTheFirstStepThereAndTheMeanForceOverItsWindow) {
  std::vector<StepSample> steps;
  for (int i = 0; i < 400; ++i) {
    StepSample s;
    s.step = i;
    s.t = 0.02 * i;
    s.depth = 1e-3 * i;
    s.tip = Vec3(s.depth, 1e-4 * i, 0);
    s.base_force = Vec3(0, 3.0, 4.0) * (i % 2 == 0 ? 1.0 : 2.0);  // |F| 5 and 10 N, alternating
    steps.push_back(s);
  }
  const DepthMeasurement m = measure_at_depth(steps, 0.0505, 0.5);
  EXPECT_EQ(m.step, 51);
  EXPECT_DOUBLE_EQ(m.tip.y(), 51e-4);
  // Steps 27..51 (25 steps, 0.5 s): 13 odd ones at 10 N, 12 even ones at 5 N.
  EXPECT_NEAR(m.force, (13 * 10.0 + 12 * 5.0) / 25.0, 1e-12);
  // Early on the window holds what there is.
  EXPECT_NEAR(measure_at_depth(steps, 0.0).force, 5.0, 1e-12);
  EXPECT_EQ(measure_at_depth(steps, 0.5).step, -1);
  EXPECT_TRUE(std::isnan(measure_at_depth(steps, 0.5).force));
  // The default window is 5 s, 250 steps at 50 Hz: a force that grows with the step averages
  // over steps 52..301 ending at the depth's step 301.
  EXPECT_DOUBLE_EQ(kDepthForceWindow, 5.0);
  for (auto& s : steps) s.base_force = Vec3(0, 3.0, 4.0) * s.step;  // |F| = 5 i
  EXPECT_NEAR(measure_at_depth(steps, 0.3005).force, 5.0 * (52 + 301) / 2.0, 1e-9);
}

TEST(ConvergenceStudy, TheCompiledInTextIsTheFileAndResolvesTheSame) {
  const Study file = load_study(kSource / "studies" / "convergence_gel.yaml");
  const Study text = convergence_study();
  EXPECT_EQ(text.yaml_text, file.yaml_text);  // rebuilt from the current file
  EXPECT_EQ(text.content_hash, file.content_hash);
  EXPECT_EQ(text.resolved_yaml, file.resolved_yaml);
  EXPECT_EQ(text.name, "convergence_gel");
  EXPECT_TRUE(text.bases.empty());
  // Five meshes per controller, points 19 mm apart on each, 10.5 cm of trajectory, one trial.
  ASSERT_EQ(text.variants.size(), 10u);
  EXPECT_EQ(text.trials, 1);
  const double sizes_mm[] = {18.93, 12.62, 9.47, 7.57, 6.31};
  for (std::size_t i = 0; i < 10; ++i) {
    const VariantSpec& v = text.variants[i];
    SCOPED_TRACE(v.name);
    EXPECT_EQ(v.controller, i < 5 ? "open-loop" : "iso-constraint");
    EXPECT_NEAR(1e3 * box_element_size(v.config), sizes_mm[i % 5], 0.005);
    EXPECT_DOUBLE_EQ(v.config.insertion.constraint_spacing, 0.019);
    EXPECT_LE(v.config.insertion.spacing_elements * box_element_size(v.config), 0.019);
    EXPECT_DOUBLE_EQ(v.config.trajectory.length, 0.105);
    EXPECT_EQ(v.config.record.every, 1);
  }
}

TEST(ConvergenceStudy, ATextStudyCannotInherit) {
  const std::string msg =
      test::input_error([] { load_study_text("study:\n  trials: 1\nbase: gel_straight.yaml\n", "inline.yaml"); });
  EXPECT_HAS(msg, "inline.yaml:3:7: base: a study given as text cannot inherit");
  EXPECT_HAS(test::input_error([] { load_study_text("", "inline.yaml"); }), "inline.yaml: the study text is empty");
  // Errors name the text as a file's path would, with line and column.
  EXPECT_HAS(test::input_error([] { load_study_text("study:\n  trails: 1\n", "inline.yaml"); }), "inline.yaml:2:3");
  EXPECT_EQ(load_study_text("study:\n  trials: 3\n", "some_name.yaml").name, "some_name");
}

}  // namespace
}  // namespace needlesteer::study
