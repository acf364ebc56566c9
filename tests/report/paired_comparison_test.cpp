// The paired comparison on a small database whose differences are chosen by hand: pairing by trial
// index over trials done in both variants, units, NULL metrics, win counts, and the JSON form.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "io/json.hpp"
#include "report/paired_comparison.hpp"
#include "store/results_db.hpp"
#include "store/store_test_util.hpp"

namespace needlesteer::report {
namespace {

constexpr double kNull = NAN;

// End-error differences A - B (mm), no ties: the exact test; end-angle differences in units of
// 1/64 rad (exact in binary) with two zeros and tied |d|: the normal approximation.
const std::vector<double> kEndDiffMm{1.5, -0.5, 2.0, 3.0, -1.0, 2.5, 0.25, -0.75, 1.25, 4.0};
const std::vector<double> kThetaSteps{0, 0, 1, -1, 2, 2, 2, -3, 4, 5};

void add_trial(Database& db, std::int64_t variant, int index, const char* status, double end_m, double theta,
               double mean_m, double rcm_m) {
  Statement st(db,
               "INSERT INTO trial (variant_id, trial_index, seed, status, end_tip_error, end_theta1, mean_tip_error,"
               " end_rcm_error) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  st.bind(1, variant).bind(2, index).bind(3, 100 + index).bind(4, status).bind(5, end_m).bind(6, theta);
  st.bind(7, mean_m).bind(8, rcm_m);
  st.run();
}

// Variants iso (A), obj (B), open; 12 trials. Pairs: trials 0..9 (iso's 10 failed, obj's 11
// diverged). B: end error (2 + i) mm, angle 1/8 rad, mean error (1 + 0.1 i) mm, RCM NULL.
// A: B + kEndDiffMm, 1/8 + kThetaSteps/64, mean error 1 mm (NULL in trial 3), RCM 0.5 mm.
void make_db(const std::filesystem::path& path) {
  ResultsDb db(path, ResultsDb::Open::kCreate);
  StudyRecord s;
  s.name = "paired";
  s.source_path = "studies/paired.yaml";
  s.content_hash = "h";
  s.trials = 12;
  s.program_version = "0.1.0";
  s.git_revision = "abc";
  s.host = "h";
  s.threads = 1;
  s.created_at = utc_now_iso8601();
  std::vector<VariantRecord> v = {{0, 0, "iso", "iso-constraint", "", ""},
                                  {0, 1, "obj", "obj-constraint", "", ""},
                                  {0, 2, "open", "open-loop", "", ""}};
  db.insert_study(s, v);
  for (int i = 0; i < 12; ++i) {
    const double b_end = (2.0 + i) * 1e-3, d = i < 10 ? kEndDiffMm[static_cast<size_t>(i)] * 1e-3 : 0.0;
    const double b_theta = 0.125, d_theta = i < 10 ? kThetaSteps[static_cast<size_t>(i)] / 64.0 : 0.0;
    add_trial(db.db(), v[0].id, i, i == 10 ? "failed" : "done", b_end + d, b_theta + d_theta, i == 3 ? kNull : 1e-3,
              0.5e-3);
    add_trial(db.db(), v[1].id, i, i == 11 ? "diverged" : "done", b_end, b_theta, (1.0 + 0.1 * i) * 1e-3, kNull);
    add_trial(db.db(), v[2].id, i, "done", 0.1, 1.0, 0.1, 0.1);  // must not leak into iso vs obj
  }
}

const MetricComparison& metric(const PairedComparison& c, const std::string& key) {
  for (const auto& m : c.metrics)
    if (m.key == key) return m;
  throw std::runtime_error("no metric " + key);
}

TEST(PairedComparison, PairsDoneTrialsAndMatchesHandStatistics) {
  testing::ScratchDir dir("paired");
  make_db(dir / "p.sqlite");
  ResultsDb db(dir / "p.sqlite", ResultsDb::Open::kExisting);
  const PairedComparison c = compare_variants(db.db(), "iso", "obj");
  EXPECT_EQ(c.study, "paired");
  EXPECT_EQ(c.done_a, 11);
  EXPECT_EQ(c.done_b, 11);
  EXPECT_EQ(c.pairs, 10);
  ASSERT_EQ(c.metrics.size(), 4u);

  // End error: B mean (2 + ... + 11)/10 = 6.5 mm; sum of d = 12.25, A mean 6.5 + 1.225 = 7.725.
  const MetricComparison& end = metric(c, "end_error_mm");
  EXPECT_EQ(end.unit, "mm");
  EXPECT_EQ(end.n, 10);
  EXPECT_NEAR(end.mean_b, 6.5, 1e-12);
  EXPECT_NEAR(end.mean_a, 7.725, 1e-12);
  EXPECT_NEAR(end.diff.mean, 1.225, 1e-12);
  const MeanCi ci = mean_ci(kEndDiffMm);
  EXPECT_NEAR(end.diff.lo, ci.lo, 1e-12);
  EXPECT_NEAR(end.diff.hi, ci.hi, 1e-12);
  EXPECT_EQ(end.a_better, 3);  // -0.5, -1, -0.75
  EXPECT_EQ(end.b_better, 7);
  EXPECT_EQ(end.ties, 0);
  // Ranks of |d|: 0.25 1, 0.5 2, 0.75 3, 1 4, 1.25 5, 1.5 6, 2 7, 2.5 8, 3 9, 4 10; W- = 2 + 3 + 4.
  EXPECT_EQ(end.wilcoxon.method, WilcoxonMethod::kExact);
  EXPECT_DOUBLE_EQ(end.wilcoxon.w_minus, 9.0);
  EXPECT_DOUBLE_EQ(end.wilcoxon.w_plus, 46.0);
  EXPECT_NEAR(end.wilcoxon.p, wilcoxon_signed_rank(kEndDiffMm).p, 1e-15);

  // End angle: steps {0, 0, 1, -1, 2, 2, 2, -3, 4, 5} / 64 rad: W+ 28.5, W- 7.5, normal p 0.15885294
  // (worked out in paired_stats_test.cpp; scaling d leaves the ranks alone).
  const MetricComparison& theta = metric(c, "end_theta1_rad");
  EXPECT_EQ(theta.unit, "rad");
  EXPECT_NEAR(theta.diff.mean, 12.0 / 64.0 / 10.0, 1e-15);
  EXPECT_EQ(theta.a_better, 2);
  EXPECT_EQ(theta.b_better, 6);
  EXPECT_EQ(theta.ties, 2);
  EXPECT_EQ(theta.wilcoxon.method, WilcoxonMethod::kNormal);
  EXPECT_EQ(theta.wilcoxon.zeros, 2);
  EXPECT_DOUBLE_EQ(theta.wilcoxon.w_plus, 28.5);
  EXPECT_NEAR(theta.wilcoxon.p, 0.15885294, 1e-8);

  // Mean error: trial 3 has no value for A: 9 pairs; d = -0.1 i mm, trial 0 a tie.
  const MetricComparison& mean = metric(c, "mean_error_mm");
  EXPECT_EQ(mean.n, 9);
  EXPECT_NEAR(mean.mean_a, 1.0, 1e-12);
  EXPECT_NEAR(mean.mean_b, 1.0 + 0.1 * (45 - 3) / 9.0, 1e-12);
  EXPECT_EQ(mean.a_better, 8);
  EXPECT_EQ(mean.ties, 1);

  // RCM push: never stored for B: no pairs, no statistics.
  const MetricComparison& rcm = metric(c, "rcm_push_mm");
  EXPECT_EQ(rcm.n, 0);
  EXPECT_TRUE(std::isnan(rcm.mean_a) && std::isnan(rcm.diff.mean) && std::isnan(rcm.wilcoxon.p));
  EXPECT_EQ(rcm.wilcoxon.method, WilcoxonMethod::kNone);
}

TEST(PairedComparison, SwappingVariantsNegatesDifferences) {
  testing::ScratchDir dir("paired_swap");
  make_db(dir / "p.sqlite");
  ResultsDb db(dir / "p.sqlite", ResultsDb::Open::kExisting);
  const auto ab = compare_variants(db.db(), "iso", "obj"), ba = compare_variants(db.db(), "obj", "iso");
  for (size_t k = 0; k < ab.metrics.size(); ++k) {
    if (ab.metrics[k].n == 0) continue;
    EXPECT_NEAR(ab.metrics[k].diff.mean, -ba.metrics[k].diff.mean, 1e-12);
    EXPECT_NEAR(ab.metrics[k].diff.lo, -ba.metrics[k].diff.hi, 1e-12);
    EXPECT_NEAR(ab.metrics[k].wilcoxon.p, ba.metrics[k].wilcoxon.p, 1e-12);
    EXPECT_EQ(ab.metrics[k].a_better, ba.metrics[k].b_better);
  }
}

TEST(PairedComparison, UnknownVariantAndEmptyDatabaseAreInputErrors) {
  testing::ScratchDir dir("paired_bad");
  make_db(dir / "p.sqlite");
  ResultsDb db(dir / "p.sqlite", ResultsDb::Open::kExisting);
  try {
    compare_variants(db.db(), "iso", "nope");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("iso, obj, open"), std::string::npos) << e.what();
  }
  ResultsDb empty(dir / "e.sqlite", ResultsDb::Open::kCreate);
  EXPECT_THROW(compare_variants(empty.db(), "iso", "obj"), InputError);
}

TEST(PairedComparison, TextAndJsonCarryTheNumbers) {
  testing::ScratchDir dir("paired_out");
  make_db(dir / "p.sqlite");
  ResultsDb db(dir / "p.sqlite", ResultsDb::Open::kExisting);
  const PairedComparison c = compare_variants(db.db(), "iso", "obj");
  const std::string text = comparison_text(c);
  EXPECT_NE(text.find("A = iso, B = obj"), std::string::npos) << text;
  EXPECT_NE(text.find("end error (mm)"), std::string::npos) << text;
  EXPECT_NE(text.find("7.7250"), std::string::npos) << text;    // mean A
  EXPECT_NE(text.find("0.1589"), std::string::npos) << text;    // the angle's p
  const io::Json j = io::parse_json(comparison_json(c)).value;  // strict JSON
  EXPECT_EQ(j["a"], "iso");
  EXPECT_EQ(j["pairs"], 10);
  EXPECT_EQ(j["confidence_level"], 0.95);
  const io::Json& end = j["metrics"]["end_error_mm"];
  EXPECT_EQ(end["n"], 10);
  EXPECT_NEAR(end["mean_diff"].get<double>(), 1.225, 1e-12);
  EXPECT_EQ(end["ci95"][0].get<double>(), c.metrics[0].diff.lo);  // numbers read back bit-exact
  EXPECT_EQ(end["ci95"][1].get<double>(), c.metrics[0].diff.hi);
  EXPECT_EQ(end["wilcoxon"]["method"], "exact");
  EXPECT_EQ(end["wilcoxon"]["tied_ranks"], c.metrics[0].wilcoxon.ties);
  EXPECT_EQ(end["a_better"], 3);
  EXPECT_NEAR(j["metrics"]["end_theta1_rad"]["wilcoxon"]["p"].get<double>(), 0.15885294, 1e-8);
  EXPECT_TRUE(j["metrics"]["rcm_push_mm"]["mean_a"].is_null());
}

}  // namespace
}  // namespace needlesteer::report
