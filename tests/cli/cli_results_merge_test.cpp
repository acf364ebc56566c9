// End-to-end: `needlesteer results` and `needlesteer merge` on databases written through the
// store, and their exit codes for bad input.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <fstream>
#include <string>
#include <vector>

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"
#include "io/json.hpp"
#include "store/results_db.hpp"
#include "store/trial_recorder.hpp"

namespace needlesteer::cli {
namespace {

using testing::CliScratch;
using testing::run_cli;

// A database with `indices` of a study (two variants) whose trial i ends with a tip error of i mm.
void make_db(const std::filesystem::path& path, const std::string& hash, const std::vector<int>& indices) {
  ResultsDb db(path, ResultsDb::Open::kCreate);
  StudyRecord s;
  s.name = "cli \"quoted\"";
  s.source_path = "studies/x.yaml";
  s.content_hash = hash;
  s.trials = 4;
  s.seed = 3;
  s.program_version = "0.1.0";
  s.git_revision = "abc";
  s.host = "h";
  s.threads = 1;
  s.created_at = utc_now_iso8601();
  std::vector<VariantRecord> v = {{0, 0, "open", "open-loop", "", ""}, {0, 1, "iso", "iso-constraint", "", ""}};
  db.insert_study(s, v);
  TrialRecorder rec(db.db());
  for (int i : indices)
    for (int k = 0; k < 2; ++k) {
      TrialResult r;
      r.status = TrialStatus::kDone;
      r.n_steps = 1;
      StepSample st;
      st.tip_error = 1e-3 * (i + 1) * (k + 1);
      st.mm_ms = 2.0;
      r.steps.push_back(st);
      rec.record({v[k].id, i}, 100 + i, r);
    }
}

TEST(CliResults, PrintsTablesAndJson) {
  CliScratch dir("results");
  make_db(dir / "r.sqlite", "h", {0, 1, 2});
  const auto text = run_cli("results '" + (dir / "r.sqlite").string() + "'", dir.path());
  ASSERT_EQ(text.code, exit_code::kOk) << text.err;
  EXPECT_NE(text.out.find("open-loop"), std::string::npos);
  EXPECT_NE(text.out.find("iso"), std::string::npos);
  EXPECT_NE(text.out.find("2.000"), std::string::npos) << text.out;  // open: errors 1, 2, 3 mm: mean 2
  const auto json = run_cli("results --json '" + (dir / "r.sqlite").string() + "'", dir.path());
  ASSERT_EQ(json.code, exit_code::kOk) << json.err;
  EXPECT_NE(json.out.find("\"name\": \"cli \\\"quoted\\\"\""), std::string::npos) << json.out;
  const io::Json j = io::parse_json(json.out).value;  // strict JSON, one object
  const auto keys = [](const io::Json& o) {
    std::vector<std::string> k;
    for (const auto& item : o.items()) k.push_back(item.key());
    return k;
  };
  EXPECT_EQ(keys(j), (std::vector<std::string>{"study", "variants"}));
  EXPECT_EQ(keys(j["study"]), (std::vector<std::string>{"name", "source_path", "content_hash", "trials", "seed",
                                                        "program_version", "git_revision", "host", "threads", "shard",
                                                        "created_at", "started_at", "finished_at"}));
  EXPECT_EQ(j["study"]["name"], "cli \"quoted\"");
  ASSERT_EQ(j["variants"].size(), 2u);
  const io::Json& open = j["variants"][0];
  EXPECT_EQ(keys(open),
            (std::vector<std::string>{"name", "controller", "trials", "status", "end_tip_error_m",
                                      "end_theta1_mean_rad", "end_theta2_mean_rad", "timings_ms", "guard", "samples"}));
  EXPECT_EQ(keys(open["status"]),
            (std::vector<std::string>{"pending", "running", "done", "failed", "diverged", "interrupted"}));
  EXPECT_EQ(keys(open["end_tip_error_m"]), (std::vector<std::string>{"mean", "std", "median", "max"}));
  EXPECT_EQ(keys(open["timings_ms"]), (std::vector<std::string>{"mm", "inv", "fe", "step"}));
  EXPECT_EQ(keys(open["samples"]),
            (std::vector<std::string>{"total", "relabelled", "off_label_share", "mean_relative_difference"}));
  EXPECT_EQ(open["status"]["done"], 3);
  EXPECT_EQ(open["end_tip_error_m"]["median"], 0.002);
  EXPECT_EQ(j["variants"][1]["end_tip_error_m"]["median"], 0.004);  // iso: 2, 4, 6 mm
  EXPECT_TRUE(j["study"]["shard"].is_null());
}

TEST(CliResults, ExitCodesForBadInput) {
  CliScratch dir("results_bad");
  EXPECT_EQ(run_cli("results", dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli("results a b", dir.path()).code, exit_code::kUsage);
  const auto missing = run_cli("results '" + (dir / "none.sqlite").string() + "'", dir.path());
  EXPECT_EQ(missing.code, exit_code::kBadInput);
  EXPECT_NE(missing.err.find("no such results database"), std::string::npos) << missing.err;
  { std::ofstream(dir / "text.sqlite") << "not a database at all, just some text in a file\n"; }
  const auto foreign = run_cli("results '" + (dir / "text.sqlite").string() + "'", dir.path());
  EXPECT_EQ(foreign.code, exit_code::kBadInput);
  EXPECT_NE(foreign.err.find("not a SQLite database"), std::string::npos) << foreign.err;
}

TEST(CliMerge, MergesShardsAndRefusesOtherStudies) {
  CliScratch dir("merge");
  make_db(dir / "s0.sqlite", "h", {0, 2});
  make_db(dir / "s1.sqlite", "h", {1, 3});
  make_db(dir / "x.sqlite", "other", {1});
  const std::string s0 = "'" + (dir / "s0.sqlite").string() + "'";
  const std::string s1 = "'" + (dir / "s1.sqlite").string() + "'";
  const auto ok = run_cli("merge '" + (dir / "m.sqlite").string() + "' " + s0 + " " + s1, dir.path());
  ASSERT_EQ(ok.code, exit_code::kOk) << ok.err;
  EXPECT_NE(ok.err.find("8 of 8 trials"), std::string::npos) << ok.err;
  const auto shown = run_cli("results --json '" + (dir / "m.sqlite").string() + "'", dir.path());
  EXPECT_NE(shown.out.find("\"done\": 4"), std::string::npos) << shown.out;
  const auto other = run_cli(
      "merge '" + (dir / "m2.sqlite").string() + "' " + s0 + " '" + (dir / "x.sqlite").string() + "'", dir.path());
  EXPECT_EQ(other.code, exit_code::kBadInput);
  EXPECT_NE(other.err.find("another study"), std::string::npos) << other.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m2.sqlite"));
  const auto exists = run_cli("merge '" + (dir / "m.sqlite").string() + "' " + s0, dir.path());
  EXPECT_EQ(exists.code, exit_code::kBadInput);
  EXPECT_EQ(run_cli("merge '" + (dir / "m3.sqlite").string() + "'", dir.path()).code, exit_code::kUsage);
}

}  // namespace
}  // namespace needlesteer::cli
