// The trial recorder (one transaction per finished trial) and the writer thread.
#include "store/trial_writer.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstring>
#include <thread>

#include "store/results_db.hpp"
#include "store/trial_recorder.hpp"
#include "store_test_util.hpp"

namespace needlesteer {
namespace {

using testing::ScratchDir;
using testing::synthetic_result;

struct Fixture {
  explicit Fixture(const ScratchDir& dir) : path(dir / "r.sqlite"), db(path, ResultsDb::Open::kCreate) {
    StudyRecord s;
    s.name = "t";
    s.content_hash = "h";
    s.trials = 8;
    s.created_at = utc_now_iso8601();
    variants = {{0, 0, "a", "open-loop", "", ""}};
    db.insert_study(s, variants);
  }
  TrialKey key(int i) const { return {variants[0].id, i}; }
  std::filesystem::path path;
  ResultsDb db;
  std::vector<VariantRecord> variants;
};

TEST(TrialRecorder, StoresRowSummaryStepsAndShape) {
  ScratchDir dir("writer");
  Fixture f(dir);
  TrialRecorder rec(f.db.db());
  const TrialResult r = synthetic_result(5, 12);
  rec.record(f.key(3), 77, r);
  Database& db = f.db.db();
  Statement t(db, "SELECT status, seed, n_steps, end_tip_error, mean_tip_error, end_depth, target_x, reason, id FROM trial");
  ASSERT_TRUE(t.step());
  EXPECT_EQ(t.column_text(0), "done");
  EXPECT_EQ(t.column_int(1), 77);
  EXPECT_EQ(t.column_int(2), 12);
  const TrialSummary s = summarize(r);
  ASSERT_GT(s.end_tip_error, 0.0);  // non-trivial
  EXPECT_DOUBLE_EQ(t.column_double(3), s.end_tip_error);
  EXPECT_DOUBLE_EQ(t.column_double(4), s.mean_tip_error);
  EXPECT_DOUBLE_EQ(t.column_double(5), s.end_depth);
  EXPECT_DOUBLE_EQ(t.column_double(6), r.target.x());
  EXPECT_TRUE(t.is_null(7));
  const std::int64_t id = t.column_int(8);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM step WHERE trial_id = " + std::to_string(id)), 12);
  Statement st(db, "SELECT tip_y, dx_rz, q1, n_constraints, eef_x FROM step WHERE step = 7");
  ASSERT_TRUE(st.step());
  EXPECT_DOUBLE_EQ(st.column_double(0), r.steps[7].tip.y());
  EXPECT_DOUBLE_EQ(st.column_double(1), r.steps[7].delta_x[5]);
  EXPECT_TRUE(st.is_null(2));  // NaN joints (no arm model) are NULL
  EXPECT_EQ(st.column_int(3), 7);
  EXPECT_DOUBLE_EQ(st.column_double(4), r.steps[7].eef_pose[0]);
  Statement sh(db, "SELECT n_nodes, nodes FROM shape");
  ASSERT_TRUE(sh.step());
  EXPECT_EQ(sh.column_int(0), 2);
  const std::string blob = sh.column_text(1);
  ASSERT_EQ(blob.size(), 48u);
  double y1 = 0;
  std::memcpy(&y1, blob.data() + 32, 8);  // node 1, y (little-endian host)
  EXPECT_DOUBLE_EQ(y1, 0.25);
}

TEST(TrialRecorder, RerunReplacesThePreviousAttempt) {
  ScratchDir dir("writer");
  Fixture f(dir);
  TrialRecorder rec(f.db.db());
  rec.mark_running(f.key(0), 9);
  EXPECT_EQ(f.db.trial_statuses().at(f.key(0)), TrialStatus::kRunning);
  TrialResult partial = synthetic_result(1, 5, TrialStatus::kInterrupted);
  partial.reason = "stopped";
  rec.record(f.key(0), 9, partial);
  EXPECT_EQ(f.db.trial_statuses().at(f.key(0)), TrialStatus::kInterrupted);
  rec.record(f.key(0), 9, synthetic_result(2, 3));
  EXPECT_EQ(f.db.trial_statuses().at(f.key(0)), TrialStatus::kDone);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM step"), 3);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE reason IS NULL"), 1);
}

TEST(TrialRecorder, OneTransactionPerTrial) {
  ScratchDir dir("writer");
  Fixture f(dir);
  TrialRecorder rec(f.db.db());
  // A failure in the middle of a trial's steps must leave nothing of that trial.
  TrialResult bad = synthetic_result(3, 6);
  bad.steps[4].step = bad.steps[3].step;  // duplicate primary key (trial_id, step)
  EXPECT_THROW(rec.record(f.key(1), 1, bad), StoreError);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial"), 0);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM step"), 0);
  rec.record(f.key(1), 1, synthetic_result(3, 6));
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM step"), 6);
  // Each record() is its own commit: another connection sees the trial at once.
  Database other(f.path, Database::Mode::kReadWrite);
  const auto before = other.query_int("SELECT COUNT(*) FROM trial");
  rec.record(f.key(2), 2, synthetic_result(4, 4));
  EXPECT_EQ(other.query_int("SELECT COUNT(*) FROM trial"), before + 1);
}

TEST(TrialWriter, WritesEverythingFromManyThreadsThroughASmallQueue) {
  ScratchDir dir("writer");
  Fixture f(dir);
  int committed = 0;
  {
    TrialWriter w(f.path, 2, [&](const TrialKey&, TrialStatus) { ++committed; });
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t)
      workers.emplace_back([&, t] {
        for (int i = t; i < 40; i += 4) {
          w.started(f.key(i), i);
          w.finished(f.key(i), i, synthetic_result(i, 3 + i % 4));
        }
      });
    for (auto& th : workers) th.join();
    w.close();
  }
  EXPECT_EQ(committed, 40);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'done'"), 40);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM step"), 10 * (3 + 4 + 5 + 6));
}

TEST(TrialWriter, AFailureReachesTheWorkersAndClose) {
  ScratchDir dir("writer");
  Fixture f(dir);
  TrialWriter w(f.path, 1);
  TrialResult bad = synthetic_result(3, 2);
  bad.steps[1].step = 0;
  w.finished(f.key(0), 0, bad);
  EXPECT_THROW(
      {
        for (int i = 1; i < 1000; ++i) w.finished(f.key(i), i, synthetic_result(i, 1));
      },
      StoreError);
  EXPECT_TRUE(w.failed());
  EXPECT_THROW(w.close(), StoreError);
}

}  // namespace
}  // namespace needlesteer
