// Trial expansion, shards, statuses, resume rules and refusals of the runner.
#include "study/runner.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "runner_test_util.hpp"
#include "store/results_summary.hpp"

namespace needlesteer::study {
namespace {

using testing::double_programs;
using testing::double_study;
using testing::RunnerScratch;

TEST(Shard, ParsesAndRefusesBadText) {
  const Shard s = Shard::parse("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_TRUE(s.holds(7));
  EXPECT_FALSE(s.holds(8));
  EXPECT_EQ(s.to_string(), "2/5");
  for (const char* bad : {"5/5", "-1/3", "1/0", "1", "a/b", "1/2/3", "1/ 2", ""})
    EXPECT_THROW(Shard::parse(bad), InputError) << bad;
}

TEST(ExpandTrials, SameSeedForEveryVariantAndShardsPartitionTheTrials) {
  const Study s = double_study(5, 3);
  const auto all = expand_trials(s, std::nullopt);
  ASSERT_EQ(all.size(), 15u);
  for (const auto& t : all) EXPECT_EQ(t.seed, trial_seed(s.seed, t.trial_index));
  EXPECT_EQ(all[0].seed, all[2].seed);
  EXPECT_NE(all[0].seed, all[3].seed);
  const auto s0 = expand_trials(s, Shard{0, 2});
  const auto s1 = expand_trials(s, Shard{1, 2});
  EXPECT_EQ(s0.size() + s1.size(), all.size());
  for (const auto& t : s0) EXPECT_EQ(t.trial_index % 2, 0);
  for (const auto& t : s1) EXPECT_EQ(t.trial_index % 2, 1);
}

TEST(Runner, RunsEveryTrialAndRecordsDivergedOnes) {
  RunnerScratch dir("basic");
  const Study s = double_study(7, 2);
  std::atomic<int> calls{0};
  const auto programs = double_programs(s, &calls);
  RunOptions o;
  o.threads = 2;
  const RunReport r = run_study(s, programs, dir / "r.sqlite", o);
  EXPECT_EQ(r.ran, 14);
  EXPECT_EQ(calls.load(), 14);
  EXPECT_FALSE(r.interrupted);
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  const auto stats = variant_stats(db.db());
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].n_done, 6);
  EXPECT_EQ(stats[0].count(TrialStatus::kDiverged), 1);  // trial 5 throws NumericalError
  Statement why(db.db(), "SELECT reason FROM trial WHERE status = 'diverged' LIMIT 1");
  ASSERT_TRUE(why.step());
  EXPECT_NE(why.column_text(0).find("inverted element"), std::string::npos);
  EXPECT_GT(stats[0].end_error_mean, 0.0);
  const auto study = db.study();
  EXPECT_EQ(study->threads, 2);
  EXPECT_TRUE(study->finished_at.has_value());
  EXPECT_EQ(db.db().query_int("SELECT COUNT(DISTINCT seed) FROM trial"), 7);
}

TEST(Runner, ResumeRunsOnlyTrialsThatAreNotResults) {
  RunnerScratch dir("resume");
  const Study s = double_study(6, 2);
  std::atomic<int> calls{0};
  const auto programs = double_programs(s, &calls);
  RunOptions o;
  o.threads = 1;
  run_study(s, programs, dir / "r.sqlite", o);
  const std::string reference = testing::dump_metrics(dir / "r.sqlite");
  {
    Database db(dir / "r.sqlite", Database::Mode::kReadWrite);
    // Leave behind what crashes and signals leave: running, interrupted, pending; and a failed
    // trial, which is a result and stays.
    db.exec(
        "UPDATE trial SET status = 'running' WHERE trial_index = 0 AND variant_id = 1;"
        "UPDATE trial SET status = 'interrupted' WHERE trial_index = 1;"
        "UPDATE trial SET status = 'pending' WHERE trial_index = 2 AND variant_id = 2;"
        "UPDATE trial SET status = 'failed', reason = 'kept' WHERE trial_index = 3 AND variant_id = 1;"
        "DELETE FROM trial WHERE trial_index = 4 AND variant_id = 2;");
  }
  calls = 0;
  const RunReport r = run_study(s, programs, dir / "r.sqlite", o);
  EXPECT_EQ(calls.load(), 1 + 2 + 1 + 1);
  EXPECT_EQ(r.ran, 5);
  EXPECT_EQ(r.skipped, 12 - 5);
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'failed' AND reason = 'kept'"), 1);
  // Undo the injected failure: then the resumed database equals the uninterrupted one.
  db.db().exec("UPDATE trial SET status = 'done', reason = NULL WHERE reason = 'kept'");
  EXPECT_EQ(testing::dump_metrics(dir / "r.sqlite"), reference);
  calls = 0;
  EXPECT_EQ(run_study(s, programs, dir / "r.sqlite", o).ran, 0);  // nothing left
  EXPECT_EQ(calls.load(), 0);
}

TEST(Runner, RefusesADatabaseOfAChangedStudy) {
  RunnerScratch dir("changed");
  const Study s = double_study(2, 1, 42, "hash-a");
  std::atomic<int> calls{0};
  run_study(s, double_programs(s, &calls), dir / "r.sqlite", {});
  const Study changed = double_study(2, 1, 43, "hash-b");
  try {
    run_study(changed, double_programs(changed, &calls), dir / "r.sqlite", {});
    FAIL() << "ran a changed study on an old database";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--fresh"), std::string::npos) << m;
    EXPECT_NE(m.find("--db"), std::string::npos) << m;
  }
  EXPECT_EQ(calls.load(), 2);
}

TEST(Runner, RefusesAnotherShardOnTheSameDatabase) {
  RunnerScratch dir("shard");
  const Study s = double_study(4, 1);
  RunOptions o;
  o.threads = 1;
  o.shard = Shard{0, 2};
  run_study(s, double_programs(s, nullptr), dir / "r.sqlite", o);
  o.shard = Shard{1, 2};
  EXPECT_THROW(run_study(s, double_programs(s, nullptr), dir / "r.sqlite", o), InputError);
  o.shard.reset();
  EXPECT_THROW(run_study(s, double_programs(s, nullptr), dir / "r.sqlite", o), InputError);
}

TEST(Runner, AStopFlagRaisedBeforehandStartsNothing) {
  RunnerScratch dir("stop");
  const Study s = double_study(3, 1);
  std::atomic<int> calls{0};
  StopFlag stop{true};
  RunOptions o;
  o.stop = &stop;
  const RunReport r = run_study(s, double_programs(s, &calls), dir / "r.sqlite", o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(calls.load(), 0);
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'pending'"), 3);
}

}  // namespace
}  // namespace needlesteer::study
