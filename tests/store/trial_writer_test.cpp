// The trial recorder (one transaction per finished trial), the writer thread, trial claims
// (several processes on one database) and the file-system check.
#include "store/trial_writer.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>
#include <thread>

#include "io/host_name.hpp"
#include "store/file_system.hpp"
#include "store/results_db.hpp"
#include "store/trial_claim.hpp"
#include "store/trial_recorder.hpp"
#include "store_test_util.hpp"

namespace needlesteer::store {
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
  Statement t(
      db, "SELECT status, seed, n_steps, end_tip_error, mean_tip_error, end_depth, target_x, reason, id FROM trial");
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
          EXPECT_TRUE(w.claim(f.key(i), i));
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

// --- Claims -------------------------------------------------------------------------------

// A claim row written by hand: status running, `owner`, heartbeat `age_s` seconds ago.
void forge_claim(Fixture& f, int trial, const std::string& owner, double age_s) {
  Statement st(f.db.db(),
               "INSERT INTO trial (variant_id, trial_index, seed, status, owner, heartbeat) VALUES (?1, ?2, 5,"
               " 'running', ?3, ?4) ON CONFLICT (variant_id, trial_index) DO UPDATE SET status = 'running',"
               " owner = excluded.owner, heartbeat = excluded.heartbeat");
  st.bind(1, f.variants[0].id).bind(2, trial).bind(3, owner).bind(4, unix_now() - age_s);
  st.run();
}

std::string owner_of(Fixture& f, int trial) {
  Statement st(f.db.db(), "SELECT owner FROM trial WHERE trial_index = ?1");
  st.bind(1, trial);
  return st.step() ? st.column_optional_text(0).value_or("NULL") : "no row";
}

// A process of this host that has exited (forked and reaped): its pid is not alive.
long dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return static_cast<long>(pid);
}

TEST(ClaimOwner, RoundTripsAndRefusesOtherText) {
  const ClaimRun run;
  const auto back = ClaimOwner::parse(run.owner_text());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->host, host_name());
  EXPECT_EQ(back->pid, static_cast<long>(getpid()));
  EXPECT_NE(back->start, "-");  // Linux: /proc/self/stat
  EXPECT_EQ(back->nonce.size(), 16u);
  EXPECT_EQ(back->to_string(), run.owner_text());
  const ClaimRun other;
  EXPECT_NE(other.owner().nonce, run.owner().nonce);
  const auto odd = ClaimOwner::parse("a:b:c:1:2:n");  // a host name with ':' still parses
  ASSERT_TRUE(odd.has_value());
  EXPECT_EQ(odd->host, "a:b:c");
  EXPECT_EQ(odd->pid, 1);
  for (const char* bad : {"", "host", "host:12:3", "host:x:3:n", ":1:2:n", "host:1:2:", "host:-1:2:n"})
    EXPECT_FALSE(ClaimOwner::parse(bad).has_value()) << bad;
}

TEST(ClaimIsLive, HeartbeatAgeOwnerProcessAndRunDecide) {
  const ClaimTiming timing{1.0, 10.0};
  const double now = unix_now();
  // No owner (a row of schema 3), or no heartbeat: nobody to wait for.
  EXPECT_FALSE(claim_is_live(std::nullopt, now, now, timing));
  EXPECT_FALSE(claim_is_live(std::string("elsewhere:1:2:abc"), std::nan(""), now, timing));
  // Another host: only the heartbeat's age tells.
  EXPECT_TRUE(claim_is_live(std::string("elsewhere:1:2:abc"), now - 9.0, now, timing));
  EXPECT_FALSE(claim_is_live(std::string("elsewhere:1:2:abc"), now - 11.0, now, timing));
  // This host: a process that exited is taken over at once, even with a fresh heartbeat.
  const std::string host = host_name();
  EXPECT_FALSE(claim_is_live(host + ":" + std::to_string(dead_pid()) + ":-:abc", now, now, timing));
  // A live process (the parent of this one) is live; with another start time it is a reused pid.
  const ClaimRun run;
  const long parent = static_cast<long>(getppid());
  EXPECT_TRUE(claim_is_live(host + ":" + std::to_string(parent) + ":-:abc", now, now, timing));
  EXPECT_FALSE(claim_is_live(host + ":" + std::to_string(parent) + ":1:abc", now, now, timing));
  // This process: live while its run lasts, not after.
  std::string ended;
  {
    const ClaimRun earlier;
    ended = earlier.owner_text();
    EXPECT_TRUE(claim_is_live(ended, now, now, timing));
  }
  EXPECT_FALSE(claim_is_live(ended, now, now, timing));
  EXPECT_TRUE(claim_is_live(run.owner_text(), now, now, timing));
  // A stale heartbeat is taken over whoever holds it.
  EXPECT_FALSE(claim_is_live(run.owner_text(), now - 11.0, now, timing));
}

TEST(TrialRecorder, ClaimsSkipLiveOnesTakeOverStaleOnesAndNeverOverwriteAResult) {
  ScratchDir dir("claims");
  Fixture f(dir);
  const ClaimRun run;
  const ClaimTiming timing{1.0, 10.0};
  TrialRecorder rec(f.db.db(), run.owner_text(), timing);
  // A new trial, a pending one, an unowned running one (a crash before schema 4): claimed.
  EXPECT_TRUE(rec.claim(f.key(0), 1));
  EXPECT_EQ(owner_of(f, 0), run.owner_text());
  f.db.add_pending({{f.key(1), 2}});
  EXPECT_TRUE(rec.claim(f.key(1), 2));
  TrialRecorder plain(f.db.db());
  plain.mark_running(f.key(2), 3);
  EXPECT_EQ(owner_of(f, 2), "NULL");
  EXPECT_TRUE(rec.claim(f.key(2), 3));
  // Another machine's live claim is skipped; its stale one is taken over.
  forge_claim(f, 3, "elsewhere:7:8:feed", 2.0);
  EXPECT_FALSE(rec.claim(f.key(3), 4));
  EXPECT_EQ(owner_of(f, 3), "elsewhere:7:8:feed");
  forge_claim(f, 4, "elsewhere:7:8:feed", 30.0);
  EXPECT_TRUE(rec.claim(f.key(4), 5));
  EXPECT_EQ(owner_of(f, 4), run.owner_text());
  // A result is never claimed, and storing one releases the claim.
  EXPECT_TRUE(rec.record(f.key(0), 1, synthetic_result(1, 3)));
  EXPECT_EQ(owner_of(f, 0), "NULL");
  EXPECT_FALSE(rec.claim(f.key(0), 1));
  // A second result for the same trial (a worker that was taken over and came back) is dropped.
  EXPECT_FALSE(rec.record(f.key(0), 1, synthetic_result(99, 5)));
  EXPECT_EQ(f.db.db().query_int("SELECT n_steps FROM trial WHERE trial_index = 0"), 3);
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM step"), 3);
  // An interrupted attempt does not release a claim another run took over; a result is stored.
  forge_claim(f, 1, "elsewhere:7:8:feed", 0.0);
  EXPECT_FALSE(rec.record(f.key(1), 2, synthetic_result(2, 2, TrialStatus::kInterrupted)));
  EXPECT_EQ(owner_of(f, 1), "elsewhere:7:8:feed");
  EXPECT_TRUE(rec.record(f.key(1), 2, synthetic_result(2, 2)));
  EXPECT_EQ(f.db.trial_statuses().at(f.key(1)), TrialStatus::kDone);
  // The heartbeat moves this run's claims only.
  Statement back(f.db.db(), "UPDATE trial SET heartbeat = 1 WHERE status = 'running'");
  back.run();
  rec.heartbeat();
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'running' AND heartbeat > 1"), 2);  // 2, 4
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE status = 'running' AND heartbeat = 1"), 1);  // 3
  const auto states = f.db.trial_states();
  EXPECT_EQ(states.at(f.key(3)).owner, std::optional<std::string>("elsewhere:7:8:feed"));
  EXPECT_GT(states.at(f.key(4)).heartbeat, unix_now() - 5.0);
}

TEST(TrialWriter, RefreshesTheHeartbeatWhileIdle) {
  ScratchDir dir("beat");
  Fixture f(dir);
  const ClaimRun run;
  TrialWriter w(f.path, 4, {}, run.owner_text(), ClaimTiming{0.05, 10.0});
  ASSERT_TRUE(w.claim(f.key(0), 1));
  Statement back(f.db.db(), "UPDATE trial SET heartbeat = 1");
  back.run();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE heartbeat > 1") == 0 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(f.db.db().query_int("SELECT COUNT(*) FROM trial WHERE heartbeat > 1"), 1)
      << "no heartbeat within 10 s at a 50 ms period";
  w.finished(f.key(0), 1, synthetic_result(1, 2));
  w.close();
  EXPECT_EQ(owner_of(f, 0), "NULL");
  EXPECT_EQ(w.lost(), 0);
}

TEST(FileSystem, NetworkFileSystemsAreNamedAndLocalOnesAreNot) {
  for (const auto& [magic, name] : std::vector<std::pair<unsigned long long, std::string>>{
           {0x6969, "nfs"}, {0xFF534D42, "cifs"}, {0xFE534D42, "smb2"}, {0x517B, "smb"}, {0x0BD00BD0, "lustre"}}) {
    const auto k = remote_file_system_kind(magic);
    ASSERT_TRUE(k.has_value()) << name;
    EXPECT_EQ(k->name, name);
    EXPECT_TRUE(k->network) << name;
  }
  const auto fuse = remote_file_system_kind(0x65735546);
  ASSERT_TRUE(fuse.has_value());
  EXPECT_FALSE(fuse->network);  // may be local: a warning, not an error
  for (unsigned long long local :
       {0xEF53ULL /*ext4*/, 0x01021994ULL /*tmpfs*/, 0x58465342ULL /*xfs*/, 0x794C7630ULL /*overlayfs*/})
    EXPECT_FALSE(remote_file_system_kind(local).has_value()) << std::hex << local;
  ScratchDir dir("fs");
  if (!std::getenv("NEEDLESTEER_TEST_FS_TYPE")) {
    // The scratch folder is local (on this machine's build disk); a file not yet there is
    // judged by its folder.
    EXPECT_FALSE(remote_file_system(dir / "not_yet" / "r.sqlite").has_value());
  }
}

}  // namespace
}  // namespace needlesteer::store
