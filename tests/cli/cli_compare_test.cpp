// End-to-end: `needlesteer results DB --compare A B [--json]` on a small database, and its exit
// codes for an unknown variant (bad input) and A == B (usage).
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"
#include "io/json.hpp"
#include "store/results_db.hpp"

namespace needlesteer::cli {
namespace {

using testing::CliScratch;
using testing::run_cli;

// The database argument, quoted for the shell (appends: GCC 12 warns falsely on "'" + string).
std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q += p.string();
  q += '\'';
  return q;
}

// Variants iso and obj, 7 trials; obj's trial 6 failed, so trials 0..5 pair up. End error: obj
// 2 mm everywhere, iso 2 mm + {1.5, -0.5, 2, 3, -1, 2.5}: mean d 1.25 mm, W- = 3, W+ = 18, exact
// two-sided p = 10/64 = 0.15625; iso better in 2 trials.
void make_db(const std::filesystem::path& path) {
  ResultsDb db(path, ResultsDb::Open::kCreate);
  const StudyRecord s{.name = "cmp",
                      .source_path = "studies/cmp.yaml",
                      .yaml = "",
                      .resolved_yaml = "",
                      .content_hash = "h",
                      .trials = 7,
                      .program_version = "0.1.0",
                      .git_revision = "abc",
                      .host = "h",
                      .threads = 1,
                      .shard = {},
                      .created_at = utc_now_iso8601(),
                      .started_at = {},
                      .finished_at = {}};
  std::vector<VariantRecord> v = {{0, 0, "iso", "iso-constraint", "", ""}, {0, 1, "obj", "obj-constraint", "", ""}};
  db.insert_study(s, v);
  const double d[] = {1.5, -0.5, 2.0, 3.0, -1.0, 2.5, 0.0};
  Statement st(db.db(),
               "INSERT INTO trial (variant_id, trial_index, seed, status, end_tip_error, end_theta1, mean_tip_error,"
               " end_rcm_error) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  for (int i = 0; i < 7; ++i)
    for (int k = 0; k < 2; ++k) {
      const double end = (2.0 + (k == 0 ? d[i] : 0.0)) * 1e-3;
      st.bind(1, v[static_cast<size_t>(k)].id).bind(2, i).bind(3, 100 + i);
      st.bind(4, k == 1 && i == 6 ? "failed" : "done").bind(5, end).bind(6, 0.1 * (k + 1));
      st.bind(7, 1e-3).bind(8, NAN);
      st.run();
    }
}

TEST(CliCompare, PrintsPairedTableAndJson) {
  CliScratch dir("compare");
  make_db(dir / "c.sqlite");
  const std::string db = quoted(dir / "c.sqlite");
  const auto text = run_cli("results " + db + " --compare iso obj", dir.path());
  ASSERT_EQ(text.code, exit_code::kOk) << text.err;
  EXPECT_NE(text.out.find("A = iso, B = obj"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("6 pair(s)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1.2500"), std::string::npos) << text.out;    // mean d of the end error
  EXPECT_NE(text.out.find("0.1562"), std::string::npos) << text.out;    // its exact p (10/64)
  EXPECT_EQ(text.out.find("variant "), std::string::npos) << text.out;  // not the summary tables

  const auto json = run_cli("results " + db + " --compare iso obj --json", dir.path());
  ASSERT_EQ(json.code, exit_code::kOk) << json.err;
  const io::Json j = io::parse_json(json.out).value;  // strict JSON, one object
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"study", "a", "b", "difference", "done", "pairs", "confidence_level",
                                            "metrics"}));
  EXPECT_EQ(j["pairs"], 6);
  const io::Json& end = j["metrics"]["end_error_mm"];
  EXPECT_EQ(end["wilcoxon"]["p"], 0.15625);
  EXPECT_EQ(end["wilcoxon"]["method"], "exact");
  EXPECT_EQ(end["wilcoxon"]["w_plus"], 18);
  EXPECT_EQ(end["wilcoxon"]["w_minus"], 3);
  EXPECT_EQ(end["a_better"], 2);
  EXPECT_EQ(end["b_better"], 4);
  EXPECT_EQ(end["ties"], 0);
  EXPECT_EQ(j["metrics"]["rcm_push_mm"]["n"], 0);
  EXPECT_TRUE(j["metrics"]["rcm_push_mm"]["mean_a"].is_null());  // NaN written as null
  EXPECT_NE(json.out.find("\"p\": 0.15625, \"method\": \"exact\", \"w_plus\": 18, \"w_minus\": 3"),
            std::string::npos)
      << json.out;  // a container of scalars stays on one line
  EXPECT_TRUE(json.out.ends_with("}\n")) << json.out;

  const auto plain = run_cli("results " + db, dir.path());  // without --compare: the summary as before
  ASSERT_EQ(plain.code, exit_code::kOk) << plain.err;
  EXPECT_NE(plain.out.find("study cmp"), std::string::npos) << plain.out;
}

TEST(CliCompare, UnknownVariantIsBadInputAndSameVariantIsUsage) {
  CliScratch dir("compare_bad");
  make_db(dir / "c.sqlite");
  const std::string db = quoted(dir / "c.sqlite");
  const auto unknown = run_cli("results " + db + " --compare iso nope", dir.path());
  EXPECT_EQ(unknown.code, exit_code::kBadInput);
  EXPECT_NE(unknown.err.find("no variant 'nope'"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("(it has: iso, obj)"), std::string::npos) << unknown.err;
  const auto same = run_cli("results " + db + " --compare iso iso", dir.path());
  EXPECT_EQ(same.code, exit_code::kUsage);
  EXPECT_NE(same.err.find("different"), std::string::npos) << same.err;
  EXPECT_EQ(run_cli("results " + db + " --compare iso", dir.path()).code, exit_code::kUsage);
}

}  // namespace
}  // namespace needlesteer::cli
