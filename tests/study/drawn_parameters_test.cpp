// Drawn study keys (`{uniform: [a, b]}` where a number stands): what the loader accepts and
// refuses, how the resolved study writes them, and that the runner draws each trial's values
// from its seed, runs the trial on them and stores them, so one trial reruns alone.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "nn/model_file.hpp"
#include "runner_test_util.hpp"
#include "study/drawn_program.hpp"
#include "study/study_test_util.hpp"

namespace needlesteer::study {
namespace {
using test::load_error;
using test::load_text;
using testing::RunnerScratch;

constexpr const char* kDrawn =
    "study: {trials: 6, seed: 3}\n"
    "tissue:\n"
    "  material: {young_modulus: {log_uniform: [5 kPa, 50 kPa]}}\n"
    "  motion: {direction: {unit_vector: any}, amplitude: {uniform: [0, 4 mm]}}\n"
    "variants:\n"
    "  - {name: a}\n"
    "  - {name: b, controller: {kind: obj-constraint}}\n";

TEST(DrawnParameters, TheLoaderKeepsEachDrawnKeyAndTheResolvedStudyWritesItsDistribution) {
  const Study s = load_text(kDrawn);
  ASSERT_EQ(s.variants.size(), 2u);
  const ParameterDraws& d = s.variants[1].config.draws;
  ASSERT_EQ(d.size(), 3u);
  const ParameterDraw& e = d.at("tissue.material.young_modulus");
  EXPECT_EQ(e.kind, DrawKind::kLogUniform);
  EXPECT_EQ(e.values, (std::vector<double>{5e3, 50e3}));
  EXPECT_HAS(e.where, ":3:29");
  EXPECT_EQ(d.at("tissue.motion.direction").kind, DrawKind::kUnitVector);
  EXPECT_EQ(d.at("tissue.motion.amplitude").values, (std::vector<double>{0.0, 4e-3}));
  EXPECT_HAS(s.resolved_yaml, "young_modulus: {log_uniform: [5000, 50000]}");
  EXPECT_HAS(s.resolved_yaml, "direction: {unit_vector: any}");
  // The resolved study reads back to the same study (same draws, same content hash).
  const Study again = load_study_text(s.resolved_yaml, "r.yaml");
  EXPECT_EQ(again.variants[1].config.draws.at("tissue.material.young_modulus").values, e.values);
  // Another range is another study.
  std::string other = kDrawn;
  other.replace(other.find("50 kPa"), 6, "40 kPa");
  EXPECT_NE(load_text(other).content_hash, s.content_hash);
}

TEST(DrawnParameters, APlainValueOverADrawnKeyEndsTheDraw) {
  const Study s = load_text(std::string(kDrawn) + "  - {name: fixed, tissue: {material: {young_modulus: 8 kPa}}}\n");
  EXPECT_EQ(s.variants[2].config.draws.count("tissue.material.young_modulus"), 0u);
  EXPECT_EQ(s.variants[2].config.draws.size(), 2u);
  EXPECT_EQ(s.variants[2].config.tissue.material.young_modulus, 8e3);
  EXPECT_HAS(s.variants[2].overrides_yaml, "young_modulus: 8000");
  StudyOverrides o;
  o.set = {"tissue.motion.amplitude=2 mm", "variants.a.needle.nodes={choice: [9, 11]}"};
  const Study t = load_text(kDrawn, o);
  EXPECT_EQ(t.variants[0].config.draws.count("tissue.motion.amplitude"), 0u);
  EXPECT_EQ(t.variants[0].config.draws.at("needle.nodes").values, (std::vector<double>{9, 11}));
  EXPECT_EQ(t.variants[1].config.draws.count("needle.nodes"), 0u);
}

TEST(DrawnParameters, BadDistributionsAreInputErrorsAtTheirPlace) {
  const auto at = [](const std::string& value) {
    return load_error("tissue:\n  material:\n    young_modulus: " + value + "\n");
  };
  EXPECT_HAS(at("{uniform: [0, 50 kPa]}"), ":3:31: tissue.material.young_modulus.uniform[0]: 0 Pa is out of range");
  EXPECT_HAS(at("{uniform: [5 kPa]}"), "tissue.material.young_modulus.uniform: got a list; expected [low, high]");
  EXPECT_HAS(at("{uniform: [50 kPa, 5 kPa]}"), "the low end must be below the high end");
  EXPECT_HAS(at("{unifrom: [5 kPa, 50 kPa]}"), "'unifrom' is not a distribution; did you mean 'uniform'?");
  EXPECT_HAS(at("{uniform: [5 mm, 50 kPa]}"), "uniform[0]");
  EXPECT_HAS(at("{choice: []}"), "expected a non-empty list of values");
  EXPECT_HAS(at("{uniform: [5 kPa, 6 kPa], choice: [5 kPa]}"), "got a mapping of 2 keys");
  EXPECT_HAS(load_error("needle: {nodes: {log_uniform: [5, 9]}}\n"),
             ":1:17: needle.nodes: got a mapping; expected an integer >= 2, or a value drawn per trial: "
             "{uniform: [a, b]} or {choice: [a, b, ...]}");
  EXPECT_HAS(load_error("tissue: {motion: {direction: {unit_vector: all}}}\n"), "expected any");
  EXPECT_HAS(load_error("study: {trials: {uniform: [1, 5]}}\n"),
             "study.trials: got a mapping; a value drawn per trial ({uniform: [a, b]} or {choice: [a, b, ...]}) is "
             "allowed in a trial's keys only");
}

// Reports the values its trial ran with: the drawn stiffness as the end error, the direction as
// the target.
class EchoProgram final : public TrialProgram {
 public:
  explicit EchoProgram(TrialConfig c) : c_(std::move(c)) {}
  TrialResult run(int, std::uint64_t, const StopFlag&) const override {
    if (c_.tissue.material.young_modulus > 45e3) throw NumericalError("echo: too stiff");
    TrialResult r;
    r.status = TrialStatus::kDone;
    r.target = c_.tissue.motion.direction;
    StepSample s;
    s.tip_error = c_.tissue.material.young_modulus;
    r.steps.push_back(s);
    r.n_steps = 1;
    return r;
  }

 private:
  TrialConfig c_;
};

ProgramFactory echo_factory() {
  return [](const VariantSpec& v) { return std::make_unique<EchoProgram>(v.config); };
}

TEST(DrawnParameters, EachTrialRunsOnItsDrawnValuesStoredWithItAndRerunsAlone) {
  RunnerScratch dir("drawn");
  const Study s = load_text(kDrawn);
  const auto programs = build_programs(s, echo_factory());
  RunOptions o;
  o.threads = 2;
  run_study(s, programs, dir / "all.sqlite", o);
  ResultsDb db(dir / "all.sqlite", ResultsDb::Open::kExisting);
  // Five values per trial (E, the direction's three components, the amplitude), every trial.
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial_parameter"), 2 * 6 * 5);
  // Both variants drew the same values for the same trial; trials differ.
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial_parameter p JOIN trial t ON p.trial_id = t.id"
                              " JOIN trial u ON u.trial_index = t.trial_index AND u.variant_id <> t.variant_id"
                              " JOIN trial_parameter q ON q.trial_id = u.id AND q.key = p.key AND q.value <> p.value"),
            0);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(DISTINCT value) FROM trial_parameter"
                              " WHERE key = 'tissue.material.young_modulus'"),
            6);
  // The trial ran on what is stored (the echo's end error is the drawn modulus)...
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial t JOIN trial_parameter p ON p.trial_id = t.id"
                              " WHERE p.key = 'tissue.material.young_modulus' AND t.status = 'done'"
                              " AND t.end_tip_error <> p.value"),
            0);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial t JOIN trial_parameter p ON p.trial_id = t.id"
                              " WHERE p.key = 'tissue.motion.direction[2]' AND t.status = 'done'"
                              " AND t.target_z <> p.value"),
            0);
  // ... also when it diverged on them (the values say why), and each drawn direction is a unit one.
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial t JOIN trial_parameter p ON p.trial_id = t.id"
                              " WHERE t.status = 'diverged' AND p.key = 'tissue.material.young_modulus'"
                              " AND p.value > 45e3"),
            db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'diverged'"));
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial WHERE ABS(target_x * target_x + target_y * target_y"
                              " + target_z * target_z - 1) > 1e-12 AND status = 'done'"),
            0);

  // `--trial 4` alone, into another database: the same values and the same result.
  RunOptions one = o;
  one.trial_indices = {4};
  const RunReport r = run_study(s, programs, dir / "one.sqlite", one);
  EXPECT_EQ(r.ran, 2);
  db.db().exec("ATTACH DATABASE '" + (dir / "one.sqlite").string() + "' AS one");
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM one.trial_parameter"), 2 * 5);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM one.trial_parameter q JOIN one.trial u ON q.trial_id = u.id"
                              " JOIN one.variant uv ON u.variant_id = uv.id JOIN main.variant tv ON tv.idx = uv.idx"
                              " JOIN main.trial t ON t.variant_id = tv.id AND t.trial_index = u.trial_index"
                              " JOIN main.trial_parameter p ON p.trial_id = t.id AND p.key = q.key"
                              " WHERE p.value = q.value AND t.end_tip_error IS u.end_tip_error"),
            2 * 5);
  RunOptions bad = o;
  bad.trial_indices = {6};
  EXPECT_HAS(test::input_error([&] { run_study(s, programs, dir / "bad.sqlite", bad); }),
             "--trial: 6 is not a trial of this study; expected 0 to 5");
}

// A drawn value that breaks a rule between keys is that trial's recorded failure, with the
// values that broke it, not the study's.
TEST(DrawnParameters, ACrossFieldRuleBrokenByADrawFailsThatTrialOnly) {
  const Study s = load_text("needle: {outer_radius: 0.5 mm, inner_radius: {uniform: [0.1 mm, 0.9 mm]}}\n");
  const DrawnParameterProgram program(s.variants[0], echo_factory());
  int failed = 0;
  for (int i = 0; i < 40; ++i) {
    const TrialResult r = program.run(i, trial_seed(s.seed, i), StopFlag{false});
    ASSERT_EQ(r.parameters.size(), 1u);
    const bool too_wide = r.parameters[0].value >= 0.5e-3;
    EXPECT_EQ(r.status, too_wide ? TrialStatus::kFailed : TrialStatus::kDone) << r.parameters[0].value;
    if (too_wide) {
      EXPECT_HAS(r.reason, "needle.inner_radius (") << r.reason;
    }
    failed += too_wide;
  }
  EXPECT_GT(failed, 5);  // half the range is too wide
  EXPECT_LT(failed, 35);
}

// controller.guard needs a model with a guard: a model without one (format version 1, trained
// before guards) is refused when the study loads, naming the file and the remedy.
TEST(GuardedVariants, AModelWithoutAGuardIsRefusedAtLoad) {
  const std::string model = (std::filesystem::path(NEEDLESTEER_SOURCE_DIR) / "models/gel_fcn_rigid.nsmodel").string();
  ASSERT_FALSE(nn::read_model_file(model).guard.has_value());  // the test's premise
  const std::string base = "variants:\n  - {name: fcn, controller: {kind: fcn, model: " + model + "}}\n";
  EXPECT_NO_THROW(load_text(base));  // it runs unguarded
  EXPECT_HAS(
      load_error(base + "  - {name: g, controller: {kind: fcn, model: " + model + ", guard: {enabled: true}}}\n"),
      "gel_fcn_rigid.nsmodel: variant 'g' sets controller.guard.enabled, but the model holds no guard");
}

}  // namespace
}  // namespace needlesteer::study
