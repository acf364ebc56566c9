// Merging shard databases, and the per-variant statistics.
#include "store/merge.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "store/results_db.hpp"
#include "store/results_summary.hpp"
#include "store/trial_recorder.hpp"
#include "store_test_util.hpp"

namespace needlesteer::store {
namespace {

using testing::ScratchDir;

// A database holding trials `indices` of a two-variant study with `hash`.
void make_shard(const std::filesystem::path& path, const std::string& hash, const std::vector<int>& indices) {
  ResultsDb db(path, ResultsDb::Open::kCreate);
  StudyRecord s;
  s.name = "m";
  s.content_hash = hash;
  s.trials = 4;
  s.shard = "x/2";
  s.created_at = utc_now_iso8601();
  std::vector<VariantRecord> v = {{0, 0, "a", "open-loop", "", ""}, {0, 1, "b", "iso-constraint", "", ""}};
  db.insert_study(s, v);
  TrialRecorder rec(db.db());
  for (int i : indices)
    for (int k = 0; k < 2; ++k) rec.record({v[k].id, i}, 100 + i, testing::synthetic_result(100 * k + i, 3 + i));
}

// Every stored value by (variant idx, trial index[, step]), ids aside.
std::string dump(const std::filesystem::path& path) {
  ResultsDb db(path, ResultsDb::Open::kExisting);
  std::string out;
  Statement t(db.db(),
              "SELECT v.idx, t.trial_index, t.seed, t.status, t.end_tip_error, t.mean_theta1, t.n_steps,"
              " (SELECT group_concat(s.tip_x || ',' || s.dx_rz, ';') FROM step s WHERE s.trial_id = t.id),"
              " (SELECT group_concat(hex(sh.nodes)) FROM shape sh WHERE sh.trial_id = t.id)"
              " FROM trial t JOIN variant v ON t.variant_id = v.id ORDER BY v.idx, t.trial_index");
  while (t.step()) {
    for (int c = 0; c < t.column_count(); ++c) out += t.column_text(c) + "|";
    out += "\n";
  }
  return out;
}

TEST(Merge, ShardsMergeIntoWhatOneDatabaseHolds) {
  ScratchDir dir("merge");
  make_shard(dir / "whole.sqlite", "h", {0, 1, 2, 3});
  make_shard(dir / "s0.sqlite", "h", {0, 2});
  make_shard(dir / "s1.sqlite", "h", {1, 3});
  const MergeReport r = merge_databases(dir / "out.sqlite", {dir / "s1.sqlite", dir / "s0.sqlite"});
  EXPECT_EQ(r.shards, 2);
  EXPECT_EQ(r.trials, 8);
  EXPECT_EQ(r.expected_trials, 8);
  const std::string whole = dump(dir / "whole.sqlite");
  ASSERT_GT(whole.size(), 100u);  // non-trivial
  EXPECT_EQ(dump(dir / "out.sqlite"), whole);
  EXPECT_NE(dump(dir / "s0.sqlite"), whole);  // the comparison can fail
  ResultsDb out(dir / "out.sqlite", ResultsDb::Open::kExisting);
  EXPECT_FALSE(out.study()->shard.has_value());
  EXPECT_EQ(out.db().query_int("SELECT COUNT(*) FROM step"), 2 * (3 + 4 + 5 + 6));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.sqlite.partial"));
}

// Shards of different studies, and overlapping shards, are refused and leave no output.
TEST(Merge, RefusesShardsOfDifferentStudiesOrOverlappingShardsAndLeavesNoOutput) {
  struct Case {
    std::string hash1;
    std::vector<int> indices1;
    std::string error;
  };
  for (const Case& c : {Case{"h2", {1, 3}, "another study"}, Case{"h", {2, 3}, "overlapping"}}) {
    SCOPED_TRACE(c.error);
    ScratchDir dir("merge");
    make_shard(dir / "s0.sqlite", "h", {0, 2});
    make_shard(dir / "s1.sqlite", c.hash1, c.indices1);
    try {
      const MergeReport r = merge_databases(dir / "out.sqlite", {dir / "s0.sqlite", dir / "s1.sqlite"});
      ADD_FAILURE() << "merged " << r.shards << " shards";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.error), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out.sqlite"));
    EXPECT_FALSE(std::filesystem::exists(dir / "out.sqlite.partial"));
  }
  ScratchDir dir("merge");
  make_shard(dir / "s0.sqlite", "h", {0, 2});
  EXPECT_THROW(merge_databases(dir / "o2.sqlite", {dir / "s0.sqlite", dir / "s0.sqlite"}), InputError);
}

TEST(Merge, NeverOverwritesAnExistingOutput) {
  ScratchDir dir("merge");
  make_shard(dir / "s0.sqlite", "h", {0});
  make_shard(dir / "out.sqlite", "h", {1});
  EXPECT_THROW(merge_databases(dir / "out.sqlite", {dir / "s0.sqlite"}), InputError);
  EXPECT_NE(dump(dir / "out.sqlite").find("\n"), std::string::npos);
}

TEST(VariantStats, CountsAndEndErrorStatistics) {
  ScratchDir dir("merge");
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate);
  StudyRecord s;
  s.name = "s";
  s.content_hash = "h";
  s.created_at = utc_now_iso8601();
  std::vector<VariantRecord> v = {{0, 0, "a", "open-loop", "", ""}};
  db.insert_study(s, v);
  TrialRecorder rec(db.db());
  const double errors[] = {1e-3, 2e-3, 4e-3};
  for (int i = 0; i < 3; ++i) {
    TrialResult r = testing::synthetic_result(i, 2);
    r.steps.back().tip_error = errors[i];
    rec.record({v[0].id, i}, i, r);
  }
  TrialResult failed;
  failed.status = TrialStatus::kFailed;
  failed.reason = "mesh";
  rec.record({v[0].id, 3}, 3, failed);
  db.add_pending({{{v[0].id, 4}, 4}});
  const auto stats = variant_stats(db.db());
  ASSERT_EQ(stats.size(), 1u);
  const VariantStats& a = stats[0];
  EXPECT_EQ(a.total, 5);
  EXPECT_EQ(a.n_done, 3);
  EXPECT_EQ(a.count(TrialStatus::kFailed), 1);
  EXPECT_EQ(a.count(TrialStatus::kPending), 1);
  EXPECT_NEAR(a.end_error_mean, 7e-3 / 3, 1e-15);
  EXPECT_NEAR(a.end_error_median, 2e-3, 1e-15);
  EXPECT_NEAR(a.end_error_max, 4e-3, 1e-15);
  const double m = 7e-3 / 3;
  const double var = ((1e-3 - m) * (1e-3 - m) + (2e-3 - m) * (2e-3 - m) + (4e-3 - m) * (4e-3 - m)) / 3;
  EXPECT_NEAR(a.end_error_std, std::sqrt(var), 1e-15);
  // The SQL view the figures use agrees.
  Statement view(db.db(), "SELECT end_error_mean_mm, end_error_std_mm, end_error_max_mm, done FROM variant_summary");
  ASSERT_TRUE(view.step());
  EXPECT_NEAR(view.column_double(0), a.end_error_mean * 1e3, 1e-9);
  EXPECT_NEAR(view.column_double(1), a.end_error_std * 1e3, 1e-6);
  EXPECT_NEAR(view.column_double(2), a.end_error_max * 1e3, 1e-9);
  EXPECT_EQ(view.column_int(3), 3);
}

}  // namespace
}  // namespace needlesteer::store
