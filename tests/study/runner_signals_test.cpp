// Signals, crashes and several processes: SIGINT marks the running trial interrupted and exits
// 130; a second signal exits at once; kill -9 at any moment leaves an intact database with every
// finished trial, and the next run resumes to the same stored metrics as an uninterrupted run.
// Two processes on one database run every trial once; a stopped or killed worker's trials are
// left to it while its claim is live and taken over once it is not (store/trial_claim.hpp).
// Each case runs the runner in a forked child (one worker thread: no TBB scheduler in the child).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include "core/layers.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "runner_test_util.hpp"
#include "study/progress.hpp"
#include "study/signals.hpp"

namespace needlesteer::study {
namespace {

using testing::double_programs;
using testing::double_study;
using testing::dump_metrics;
using testing::RunnerScratch;
using testing::StepHook;

constexpr int kTrials = 8;

Study signal_study() { return double_study(kTrials, 1, 7, "hash-signals"); }

std::int64_t count_status(const std::filesystem::path& db, const std::string& status) {
  Database d(db, Database::Mode::kReadWrite);
  sqlite3_busy_timeout(d.handle(), 5000);
  return d.query_int("SELECT COUNT(*) FROM trial WHERE status = '" + status + "'");
}

// Blocks (up to 20 s) until `n` trials are committed with `status`: makes "finished (or marked
// running) before the signal" exact instead of a race with the writer thread. It runs in the
// forked child, where a gtest failure would not reach the parent: on a timeout it says so on
// stderr and the child exits with kTimedOut, which the parent's exit-code checks report.
constexpr int kTimedOut = 98;
void wait_status(const std::filesystem::path& db, const std::string& status, int n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (count_status(db, status) < n) {
    if (std::chrono::steady_clock::now() >= deadline) {
      std::fprintf(stderr, "runner_signals_test: timed out after 20 s waiting for %d trials '%s' (have %lld)\n", n,
                   status.c_str(), static_cast<long long>(count_status(db, status)));
      _exit(kTimedOut);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}
void wait_done(const std::filesystem::path& db, int n) { wait_status(db, "done", n); }

// "the child timed out" rather than a bare exit code mismatch.
std::string child_status_text(int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == kTimedOut)
    return "the child timed out waiting for the database (see its stderr)";
  if (WIFEXITED(status)) return "the child exited with " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "the child was killed by signal " + std::to_string(WTERMSIG(status));
  return "the child ended with status " + std::to_string(status);
}

// Runs the study in a child process that exits as the CLI does (130 when interrupted).
pid_t spawn_runner(const std::filesystem::path& db, StepHook hook, double step_sleep_s = 0.0) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  int code = 1;
  try {
    StopFlag stop{false};
    StopSignals signals(stop);
    const Study s = signal_study();
    RunOptions o;
    o.threads = 1;
    o.stop = &stop;
    const RunReport r = run_study(s, double_programs(s, nullptr, hook, step_sleep_s), db, o);
    code = r.interrupted ? 130 : 0;
  } catch (...) {
    code = 99;
  }
  _exit(code);
}

int wait_child(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::string integrity(const std::filesystem::path& db) {
  Database d(db, Database::Mode::kReadWrite);
  Statement st(d, "PRAGMA integrity_check");
  return st.step() ? st.column_text(0) : "no answer";
}

// Every `done` trial has all its steps (the double records n_steps of them).
std::int64_t incomplete_done_trials(const std::filesystem::path& db) {
  Database d(db, Database::Mode::kReadWrite);
  return d.query_int(
      "SELECT COUNT(*) FROM trial t WHERE t.status = 'done' AND"
      " (SELECT COUNT(*) FROM step s WHERE s.trial_id = t.id) != t.n_steps");
}

bool has_trials_table(const std::filesystem::path& db) {
  if (!std::filesystem::exists(db)) return false;
  Database d(db, Database::Mode::kReadWrite);
  sqlite3_busy_timeout(d.handle(), 5000);  // a worker may be creating it
  return d.query_int("SELECT COUNT(*) FROM sqlite_schema WHERE name = 'trial'") == 1;
}

std::string reference_dump(const RunnerScratch& dir) {
  const Study s = signal_study();
  RunOptions o;
  o.threads = 1;
  run_study(s, double_programs(s, nullptr), dir / "reference.sqlite", o);
  return dump_metrics(dir / "reference.sqlite");
}

// Resumes in this process; returns how many trials it had to run.
int resume(const std::filesystem::path& db) {
  const Study s = signal_study();
  std::atomic<int> calls{0};
  RunOptions o;
  o.threads = 1;
  run_study(s, double_programs(s, &calls), db, o);
  return calls.load();
}

TEST(RunnerSignals, SigintInterruptsTheRunningTrialAndExits130) {
  RunnerScratch dir("sigint");
  const auto db = dir / "r.sqlite";
  const int status = wait_child(spawn_runner(db, [&](int, int trial, int step) {
    if (trial == 2 && step == 3) {
      wait_done(db, 2);
      raise(SIGINT);
    }
  }));
  ASSERT_TRUE(WIFEXITED(status)) << child_status_text(status);
  ASSERT_EQ(WEXITSTATUS(status), 130) << child_status_text(status);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(count_status(db, "done"), 2);
  EXPECT_EQ(count_status(db, "interrupted"), 1);
  EXPECT_EQ(count_status(db, "pending"), kTrials - 3);
  EXPECT_EQ(resume(db), kTrials - 2);
  EXPECT_EQ(dump_metrics(db), reference_dump(dir));
}

TEST(RunnerSignals, ASecondSignalExitsAtOnce) {
  RunnerScratch dir("sigint2");
  const auto db = dir / "r.sqlite";
  const int status = wait_child(spawn_runner(db, [&](int, int trial, int step) {
    if (trial == 2 && step == 3) {
      wait_done(db, 2);
      raise(SIGINT);
      raise(SIGTERM);
      std::this_thread::sleep_for(std::chrono::seconds(20));  // never reached: the handler exits
    }
  }));
  ASSERT_TRUE(WIFEXITED(status)) << child_status_text(status);
  ASSERT_EQ(WEXITSTATUS(status), 130) << child_status_text(status);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(count_status(db, "done"), 2);
  EXPECT_EQ(count_status(db, "interrupted"), 0);  // no time to record it: it reruns as running/pending
  EXPECT_EQ(resume(db), kTrials - 2);
  EXPECT_EQ(dump_metrics(db), reference_dump(dir));
}

TEST(RunnerSignals, KillNineKeepsEveryFinishedTrialAndResumes) {
  RunnerScratch dir("kill9");
  const auto db = dir / "r.sqlite";
  const int status = wait_child(spawn_runner(db, [&](int, int trial, int step) {
    if (trial == 3 && step == 2) {
      wait_done(db, 3);
      wait_status(db, "running", 1);  // the writer thread commits the mark asynchronously
      raise(SIGKILL);
    }
  }));
  ASSERT_TRUE(WIFSIGNALED(status)) << child_status_text(status);
  ASSERT_EQ(WTERMSIG(status), SIGKILL) << child_status_text(status);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(count_status(db, "done"), 3);
  EXPECT_EQ(count_status(db, "running"), 1);
  EXPECT_EQ(incomplete_done_trials(db), 0);
  EXPECT_EQ(resume(db), kTrials - 3);
  EXPECT_EQ(dump_metrics(db), reference_dump(dir));
}

TEST(RunnerSignals, KillNineAtArbitraryMomentsNeverCorrupts) {
  RunnerScratch dir("kill9any");
  const auto db = dir / "r.sqlite";
  // Kill a slow run at several moments (wherever it is: inside a commit, between trials, ...).
  // A kill before the schema is committed checks nothing; on a loaded machine the early ones
  // may all land there, so later kills wait longer (doubling from 97 ms, up to 6 more) until
  // at least 3 kills have found a database to check.
  std::vector<int> delays{1, 7, 19, 43, 97};
  int checked = 0;
  for (std::size_t i = 0; i < delays.size(); ++i) {
    const int delay_ms = delays[i];
    const pid_t pid = spawn_runner(db, {}, 0.003);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    wait_child(pid);
    if (i + 1 == delays.size() && checked + (has_trials_table(db) ? 1 : 0) < 3 && delays.size() < 11)
      delays.push_back(2 * delay_ms);
    if (!has_trials_table(db)) continue;  // killed before the schema was committed
    ASSERT_EQ(integrity(db), "ok") << "after a kill at " << delay_ms << " ms";
    EXPECT_EQ(incomplete_done_trials(db), 0);
    ++checked;
  }
  ASSERT_GE(checked, 3) << "only " << checked << " of " << delays.size()
                        << " kills found a database to check (the last after " << delays.back() << " ms)";
  const bool any = has_trials_table(db);
  const std::int64_t done_before = any ? count_status(db, "done") : 0;
  const std::int64_t diverged_before = any ? count_status(db, "diverged") : 0;
  EXPECT_EQ(resume(db), kTrials - done_before - diverged_before);
  EXPECT_EQ(dump_metrics(db), reference_dump(dir));
}

// --- Several processes on one database ------------------------------------------------------

Study workers_study() { return double_study(12, 2, 11, "hash-workers"); }

// A worker process: runs `study` on `db` (one thread), writes how many trials its programs ran
// to `calls_file`, exits 0 (130 when interrupted, 99 on an error).
pid_t spawn_worker(const std::filesystem::path& db, const Study& study, const std::filesystem::path& calls_file,
                   StepHook hook, double step_sleep_s, ClaimTiming timing = {}) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  int code = 1;
  try {
    std::atomic<int> calls{0};
    RunOptions o;
    o.threads = 1;
    o.claims = timing;
    const RunReport r = run_study(study, double_programs(study, &calls, hook, step_sleep_s), db, o);
    std::ofstream(calls_file) << calls.load() << "\n";
    code = r.interrupted ? 130 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "worker: %s\n", e.what());
    code = 99;
  }
  _exit(code);
}

int read_calls(const std::filesystem::path& f) {
  std::ifstream in(f);
  int n = -1;
  in >> n;
  return n;
}

// In the parent: waits (up to 20 s) until the database exists and holds `n` done trials.
bool parent_wait_done(const std::filesystem::path& db, int n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      if (has_trials_table(db) && count_status(db, "done") >= n) return true;
    } catch (const StoreError&) {  // the worker holds the file while it makes the schema
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string reference_dump_of(const RunnerScratch& dir, const Study& s) {
  RunOptions o;
  o.threads = 1;
  run_study(s, double_programs(s, nullptr), dir / "reference.sqlite", o);
  return dump_metrics(dir / "reference.sqlite");
}

TEST(RunnerWorkers, TwoProcessesOnOneDatabaseRunEveryTrialOnceWithTheSingleRunsResults) {
  RunnerScratch dir("workers");
  const auto db = dir / "r.sqlite";
  const Study s = workers_study();
  const int total = s.trials * static_cast<int>(s.variants.size());
  const pid_t a = spawn_worker(db, s, dir / "a.calls", {}, 0.004);
  ASSERT_TRUE(parent_wait_done(db, 1)) << "the first worker stored no trial within 20 s";
  const pid_t b = spawn_worker(db, s, dir / "b.calls", {}, 0.004);
  const int sa = wait_child(a), sb = wait_child(b);
  ASSERT_TRUE(WIFEXITED(sa) && WEXITSTATUS(sa) == 0) << child_status_text(sa);
  ASSERT_TRUE(WIFEXITED(sb) && WEXITSTATUS(sb) == 0) << child_status_text(sb);
  const int ca = read_calls(dir / "a.calls"), cb = read_calls(dir / "b.calls");
  EXPECT_EQ(ca + cb, total) << "trials run: " << ca << " + " << cb;
  EXPECT_GT(ca, 0);
  EXPECT_GT(cb, 0) << "the second worker ran nothing: not useful";
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(count_status(db, "running") + count_status(db, "pending"), 0);
  {
    Database d(db, Database::Mode::kReadWrite);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial"), total);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE owner IS NOT NULL OR heartbeat IS NOT NULL"), 0);
  }
  EXPECT_EQ(dump_metrics(db), reference_dump_of(dir, s));
}

// Records what the runner tells its observer.
struct SeenBegin : RunObserver {
  int to_run = -1, already = -1, held = -1, took_over_count = 0;
  void begin(int t, int a, int h) override { to_run = t, already = a, held = h; }
  void committed(int, TrialStatus) override {}
  void took_over() override { ++took_over_count; }
  void end() override {}
};

TEST(RunnerWorkers, AStoppedWorkersTrialIsLeftToItUntilItsHeartbeatIsStaleThenTakenOver) {
  RunnerScratch dir("stopped");
  const auto db = dir / "r.sqlite";
  const Study s = signal_study();
  const ClaimTiming timing{0.05, 3.0};
  // The worker stops itself (SIGSTOP: alive, but its heartbeat stops) inside trial 1.
  const pid_t a = spawn_worker(
      db, s, dir / "a.calls",
      [&](int, int trial, int step) {
        if (trial == 1 && step == 2) {
          wait_done(db, 1);
          raise(SIGSTOP);
        }
      },
      0.0, timing);
  int status = 0;
  ASSERT_EQ(waitpid(a, &status, WUNTRACED), a);
  ASSERT_TRUE(WIFSTOPPED(status)) << child_status_text(status);
  const auto stopped_at = std::chrono::steady_clock::now();

  // At once: trial 1 is the stopped worker's (a live process, a fresh heartbeat): left to it.
  std::atomic<int> calls{0};
  SeenBegin seen;
  RunOptions o;
  o.threads = 1;
  o.claims = timing;
  o.observer = &seen;
  const RunReport first = run_study(s, double_programs(s, &calls), db, o);
  EXPECT_EQ(seen.held, 1);
  EXPECT_EQ(seen.already, 1);
  EXPECT_EQ(seen.to_run, kTrials - 2);
  EXPECT_EQ(first.held_by_others, 1);
  EXPECT_EQ(first.taken_over, 0);
  EXPECT_EQ(calls.load(), kTrials - 2);
  EXPECT_EQ(count_status(db, "running"), 1);
  ASSERT_LT(std::chrono::steady_clock::now() - stopped_at, std::chrono::duration<double>(timing.stale_after_s))
      << "the machine is too slow for this test's 3 s stale limit";

  // Once its heartbeat is older than the limit, the trial is taken over.
  std::this_thread::sleep_until(stopped_at + std::chrono::duration<double>(timing.stale_after_s + 0.3));
  calls = 0;
  const RunReport second = run_study(s, double_programs(s, &calls), db, o);
  EXPECT_EQ(second.held_by_others, 0);
  EXPECT_EQ(seen.to_run, 1);
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(count_status(db, "running"), 0);
  const std::string after_takeover = dump_metrics(db);

  // The worker comes back, finishes its copy of trial 1 and finds it stored: nothing changes.
  kill(a, SIGCONT);
  const int end = wait_child(a);
  ASSERT_TRUE(WIFEXITED(end) && WEXITSTATUS(end) == 0) << child_status_text(end);
  EXPECT_EQ(read_calls(dir / "a.calls"), 2);  // trials 0 and 1; every other one was stored
  EXPECT_EQ(dump_metrics(db), after_takeover);
  EXPECT_EQ(after_takeover, reference_dump(dir));
}

TEST(RunnerWorkers, AKilledWorkersTrialIsTakenOverByARunningWorkerOnceItsHeartbeatIsStale) {
  RunnerScratch dir("killed");
  const auto db = dir / "r.sqlite";
  const Study s = signal_study();
  const ClaimTiming timing{0.05, 1.5};
  const int status = wait_child(spawn_worker(
      db, s, dir / "a.calls",
      [&](int, int trial, int step) {
        if (trial == 1 && step == 2) {
          wait_done(db, 1);
          raise(SIGKILL);
        }
      },
      0.0, timing));
  ASSERT_TRUE(WIFSIGNALED(status)) << child_status_text(status);
  // A worker of another machine (no process to look at, only the heartbeat's age): the same
  // claim under another host name.
  {
    Database d(db, Database::Mode::kReadWrite);
    d.exec("UPDATE trial SET owner = 'another-host' || substr(owner, instr(owner, ':')) WHERE status = 'running'");
    ASSERT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE owner LIKE 'another-host:%'"), 1);
  }
  std::ostringstream log;
  Progress progress(log, Progress::Style::kLines);
  std::atomic<int> calls{0};
  bool slept = false;
  RunOptions o;
  o.threads = 1;
  o.claims = timing;
  o.observer = &progress;
  // The first trial this worker runs outlasts the claim's stale limit, so when the worker reaches
  // the held trial (last in its list) the claim has gone stale.
  const RunReport r = run_study(
      s,
      double_programs(s, &calls,
                      [&](int, int, int) {
                        if (!slept)
                          std::this_thread::sleep_for(std::chrono::duration<double>(timing.stale_after_s + 0.3));
                        slept = true;
                      }),
      db, o);
  EXPECT_EQ(r.held_by_others, 1);
  EXPECT_EQ(r.taken_over, 1);
  EXPECT_EQ(calls.load(), kTrials - 1);
  EXPECT_NE(log.str().find("needlesteer: 6 trial(s) to run (1 already in the database, 1 held by other live workers)"),
            std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("took over a trial"), std::string::npos) << log.str();
  EXPECT_EQ(count_status(db, "running"), 0);
  EXPECT_EQ(dump_metrics(db), reference_dump(dir));
}

}  // namespace
}  // namespace needlesteer::study
