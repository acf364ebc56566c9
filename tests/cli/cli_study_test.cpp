// End-to-end: `needlesteer study` on the smoke study with the real insertion program, resume,
// refusals, exit codes for usage errors and bad studies, two processes on one database, and the
// network file system check.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"
#include "store/sqlite.hpp"
#include "study/runner_test_util.hpp"

namespace needlesteer::cli {
namespace {

using testing::cat;
using testing::CliScratch;
using testing::run_cli;

const std::string kSmoke = cat({"'", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml'"});

TEST(CliStudy, RunsResumesAndReports) {
  CliScratch dir("study");
  const std::string db = cat({"'", (dir / "s.sqlite").string(), "'"});
  const auto run = run_cli(cat({"study ", kSmoke, " --trials 2 --threads 2 --db ", db}), dir.path());
  ASSERT_EQ(run.code, exit_code::kOk) << run.err;
  EXPECT_NE(run.err.find("2/2 trials"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("open-loop"), std::string::npos) << run.err;  // closing table
  const auto json = run_cli(cat({"results --json ", db}), dir.path());
  ASSERT_EQ(json.code, exit_code::kOk) << json.err;
  EXPECT_NE(json.out.find("\"done\": 2"), std::string::npos) << json.out;
  EXPECT_EQ(json.out.find("\"mean\": null"), std::string::npos) << json.out;  // errors were stored
  // Resume: nothing left to run.
  const auto again = run_cli(cat({"study ", kSmoke, " --trials 2 --quiet --db ", db}), dir.path());
  ASSERT_EQ(again.code, exit_code::kOk) << again.err;
  EXPECT_EQ(again.err, "");
  // A changed study is refused, suggesting --fresh; --fresh starts over.
  const auto changed = run_cli(cat({"study ", kSmoke, " --trials 2 --set record.every=4 --db ", db}), dir.path());
  EXPECT_EQ(changed.code, exit_code::kBadInput);
  EXPECT_NE(changed.err.find("--fresh"), std::string::npos) << changed.err;
  const auto fresh =
      run_cli(cat({"study ", kSmoke, " --trials 1 --set record.every=4 --fresh --quiet --db ", db}), dir.path());
  ASSERT_EQ(fresh.code, exit_code::kOk) << fresh.err;
  EXPECT_NE(run_cli(cat({"results --json ", db}), dir.path()).out.find("\"done\": 1"), std::string::npos);
}

TEST(CliStudy, DefaultDatabaseIsUnderResults) {
  CliScratch dir("study_default");
  const auto run = run_cli(cat({"study ", kSmoke, " --trials 1 --quiet"}), dir.path(), /*in_scratch=*/true);
  ASSERT_EQ(run.code, exit_code::kOk) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "results/smoke.sqlite"));
}

TEST(CliStudy, ExitCodesForUsageErrorsAndBadStudies) {
  CliScratch dir("study_bad");
  const std::string db = cat({"'", (dir / "s.sqlite").string(), "'"});
  EXPECT_EQ(run_cli("study", dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli(cat({"study ", kSmoke, " --threads -1 --db ", db}), dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli(cat({"study ", kSmoke, " --bogus --db ", db}), dir.path()).code, exit_code::kUsage);
  const auto shard = run_cli(cat({"study ", kSmoke, " --shard 3/2 --db ", db}), dir.path());
  EXPECT_EQ(shard.code, exit_code::kBadInput);
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
  EXPECT_EQ(run_cli(cat({"study '", (dir / "missing.yaml").string(), "' --db ", db}), dir.path()).code,
            exit_code::kBadInput);
  { std::ofstream(dir / "bad.yaml") << "study:\n  trials: 2\ntisue:\n  material: {}\n"; }
  const auto bad = run_cli(cat({"study '", (dir / "bad.yaml").string(), "' --db ", db}), dir.path());
  EXPECT_EQ(bad.code, exit_code::kBadInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.sqlite"));  // bad input creates no database
  // --fresh never deletes a file that is not a results database.
  { std::ofstream(dir / "notes.sqlite") << "precious notes that are not a database\n"; }
  const auto foreign =
      run_cli(cat({"study ", kSmoke, " --trials 1 --fresh --db '", (dir / "notes.sqlite").string(), "'"}), dir.path());
  EXPECT_EQ(foreign.code, exit_code::kBadInput);
  std::ifstream in(dir / "notes.sqlite");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "precious notes that are not a database");
  // An empty file (what `sqlite3 file.sqlite` leaves after a look at a missing database) holds
  // nothing: --fresh replaces it.
  { std::ofstream empty(dir / "empty.sqlite"); }
  const auto empty = run_cli(
      cat({"study ", kSmoke, " --trials 1 --fresh --quiet --db '", (dir / "empty.sqlite").string(), "'"}), dir.path());
  EXPECT_EQ(empty.code, exit_code::kOk) << empty.err;
}

// validate checks what study builds: a garbage Gmsh mesh file is bad input there too (issue 14).
TEST(CliStudy, ValidateRefusesAMeshFileThatDoesNotLoad) {
  CliScratch dir("validate_mesh");
  { std::ofstream(dir / "garbage.msh") << "this is not a mesh\n$MeshFormat\nnonsense\n"; }
  const auto v =
      run_cli(cat({"validate ", kSmoke,
                   " --set tissue.mesh.source=gmsh --set 'tissue.mesh.file=", (dir / "garbage.msh").string(), "'"}),
              dir.path());
  EXPECT_EQ(v.code, exit_code::kBadInput) << v.err;
  EXPECT_NE(v.err.find("garbage.msh"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("Gmsh cannot read"), std::string::npos) << v.err;
  EXPECT_EQ(run_cli(cat({"validate ", kSmoke}), dir.path()).code, exit_code::kOk);
}

// Under a file-size limit (a stand-in for a full disk) the write error is reported (exit 1),
// not a death by SIGXFSZ (exit 153), and the trials committed before it are intact.
TEST(CliStudy, AFileSizeLimitIsAReportedErrorNotASignal) {
  CliScratch dir("fsize");
  const std::string db = (dir / "f.sqlite").string();
  const std::string cmd = cat({"(ulimit -f 400; exec '", NEEDLESTEER_EXE, "' study ", kSmoke,
                               " --quiet --set record.every=1 --set dataset.record=true --db '", db, "') 2>'",
                               (dir / "err.txt").string(), "'"});
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(status), exit_code::kRuntimeFailure);
  std::ifstream in(dir / "err.txt");
  std::stringstream err;
  err << in.rdbuf();
  EXPECT_NE(err.str().find("error: "), std::string::npos) << err.str();
  Database d(db, Database::Mode::kReadWrite);
  Statement check(d, "PRAGMA integrity_check");
  ASSERT_TRUE(check.step());
  EXPECT_EQ(check.column_text(0), "ok");
  EXPECT_LT(d.query_int("SELECT COUNT(*) FROM trial WHERE status = 'done'"), 3);  // guard: the limit was hit
}

// --variant runs only the named variants; a later run without it resumes the others, and an
// unknown name is bad input that lists the study's variants.
TEST(CliStudy, VariantRunsOnlyTheNamedVariantsAndALaterRunTheRest) {
  CliScratch dir("variant");
  {
    std::ifstream smoke(std::string(NEEDLESTEER_SOURCE_DIR) + "/studies/smoke.yaml");
    std::ofstream out(dir / "two.yaml");
    out << smoke.rdbuf() << "\nvariants:\n  - name: push\n    controller: {kind: open-loop}\n"
        << "  - name: slow\n    trajectory: {target_speed: 1 mm/s}\n";
  }
  const std::string db = (dir / "v.sqlite").string();
  const std::string study =
      cat({"study '", (dir / "two.yaml").string(), "' --quiet --trials 2 --set trajectory.length=1cm --db '", db, "'"});
  const auto first = run_cli(cat({study, " --variant slow"}), dir.path());
  ASSERT_EQ(first.code, exit_code::kOk) << first.err;
  {
    Database d(db, Database::Mode::kReadWrite);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial t JOIN variant v ON t.variant_id = v.id WHERE v.name = 'slow'"
                          " AND t.status = 'done'"),
              2);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial t JOIN variant v ON t.variant_id = v.id WHERE v.name = 'push'"),
              0);
  }
  const auto unknown = run_cli(cat({study, " --variant fast"}), dir.path());
  EXPECT_EQ(unknown.code, exit_code::kBadInput);
  EXPECT_NE(unknown.err.find("no variant 'fast' (its variants: push, slow)"), std::string::npos) << unknown.err;
  const auto rest = run_cli(study, dir.path());
  ASSERT_EQ(rest.code, exit_code::kOk) << rest.err;
  Database d(db, Database::Mode::kReadWrite);
  EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE status = 'done'"), 4);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "this run ran N trial(s)" of a run's stderr, or -1.
int trials_ran(const std::string& err) {
  std::smatch m;
  return std::regex_search(err, m, std::regex("this run ran ([0-9]+) trial")) ? std::stoi(m[1]) : -1;
}

// Two processes started together on one (new) database share the trials: every trial runs once
// (their counts add up), and the stored metrics equal a single process's run.
TEST(CliStudy, TwoProcessesOnOneDatabaseRunEachTrialOnce) {
  CliScratch dir("workers");
  const std::string db = (dir / "w.sqlite").string();
  const std::string run = cat({"'", NEEDLESTEER_EXE, "' study ", kSmoke, " --trials 4 --threads 1 --db '", db, "'"});
  const std::string cmd = cat({"cd '", dir.path().string(), "' && { ", run, " 2>a.err & a=$!; ", run,
                               " 2>b.err; b=$?; wait $a; exit $(( $? * 16 + b )); }"});
  const int status = std::system(cmd.c_str());
  const std::string a = slurp(dir / "a.err"), b = slurp(dir / "b.err");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status << "\n" << a << "\n" << b;
  EXPECT_EQ(trials_ran(a) + trials_ran(b), 4) << a << "\n" << b;
  EXPECT_GE(trials_ran(a), 0) << a;
  EXPECT_GE(trials_ran(b), 0) << b;
  const auto single =
      run_cli(cat({"study ", kSmoke, " --trials 4 --threads 2 --quiet --db '", (dir / "single.sqlite").string(), "'"}),
              dir.path());
  ASSERT_EQ(single.code, exit_code::kOk) << single.err;
  const std::string shared = testing::dump_metrics(db);
  EXPECT_NE(shared.find("0 open-loop 3|"), std::string::npos) << "guard: trial 3 is stored\n" << shared;
  EXPECT_EQ(shared, testing::dump_metrics(dir / "single.sqlite"));
  Database d(db, Database::Mode::kReadWrite);
  EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE status = 'done' AND owner IS NULL"), 4);
}

// While another live worker holds trials of the database, --fresh (which deletes it) is refused.
TEST(CliStudy, FreshIsRefusedWhileAnotherLiveWorkerHoldsTrials) {
  CliScratch dir("fresh_live");
  const std::string db = (dir / "f.sqlite").string();
  const std::string study = cat({"study ", kSmoke, " --trials 1 --quiet --db '", db, "'"});
  ASSERT_EQ(run_cli(study, dir.path()).code, exit_code::kOk);
  {
    Database d(db, Database::Mode::kReadWrite);
    d.exec("UPDATE trial SET status = 'running', owner = 'another-host:1:2:abc', heartbeat = strftime('%s', 'now')");
  }
  const auto fresh = run_cli(cat({study, " --fresh"}), dir.path());
  EXPECT_EQ(fresh.code, exit_code::kBadInput);
  EXPECT_NE(fresh.err.find("another live worker (another-host:1:2:abc)"), std::string::npos) << fresh.err;
  EXPECT_TRUE(std::filesystem::exists(db));
  {
    Database d(db, Database::Mode::kReadWrite);  // an old heartbeat: the worker is gone
    d.exec("UPDATE trial SET heartbeat = strftime('%s', 'now') - 3600");
  }
  EXPECT_EQ(run_cli(cat({study, " --fresh"}), dir.path()).code, exit_code::kOk);
}

// A database on a network file system is refused with the reason (the file system type comes
// from the test seam NEEDLESTEER_TEST_FS_TYPE, an f_type as statfs reports it); FUSE and
// --allow-network-fs warn.
TEST(CliStudy, ADatabaseOnANetworkFileSystemIsRefused) {
  CliScratch dir("nfs");
  const std::string db = (dir / "n.sqlite").string();
  const std::string study = cat({"study ", kSmoke, " --trials 1 --quiet --set trajectory.length=5mm --db '", db, "'"});
  setenv("NEEDLESTEER_TEST_FS_TYPE", "0x6969", 1);
  const auto nfs = run_cli(study, dir.path());
  const bool refused_left_nothing = !std::filesystem::exists(db);
  const auto allowed = run_cli(cat({study, " --allow-network-fs"}), dir.path());
  setenv("NEEDLESTEER_TEST_FS_TYPE", "0x65735546", 1);
  const auto fuse = run_cli(cat({study, " --fresh"}), dir.path());
  unsetenv("NEEDLESTEER_TEST_FS_TYPE");
  EXPECT_EQ(nfs.code, exit_code::kBadInput) << nfs.err;
  EXPECT_NE(nfs.err.find("is on a network file system (nfs), which is not supported"), std::string::npos) << nfs.err;
  EXPECT_NE(nfs.err.find("--shard I/N"), std::string::npos) << nfs.err;
  EXPECT_TRUE(refused_left_nothing);
  EXPECT_EQ(allowed.code, exit_code::kOk) << allowed.err;
  EXPECT_NE(allowed.err.find("warning: " + db + " is on a network file system (nfs)"), std::string::npos)
      << allowed.err;
  EXPECT_EQ(fuse.code, exit_code::kOk) << fuse.err;
  EXPECT_NE(fuse.err.find("is on a FUSE file system"), std::string::npos) << fuse.err;
  const auto local = run_cli(study, dir.path());
  EXPECT_EQ(local.code, exit_code::kOk);
  EXPECT_EQ(local.err, "");  // this machine's scratch folder is local: no warning
}

}  // namespace
}  // namespace needlesteer::cli
