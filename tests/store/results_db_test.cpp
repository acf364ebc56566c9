// Opening, ownership and version checks of the results database, and the study records.
#include "store/results_db.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <regex>

#include "core/error.hpp"
#include "needlesteer/results_schema.hpp"
#include "store/sqlite.hpp"
#include "store_test_util.hpp"

namespace needlesteer::store {
namespace {

using testing::ScratchDir;

StudyRecord sample_study() {
  StudyRecord s;
  s.name = "gel";
  s.source_path = "studies/gel.yaml";
  s.yaml = "study: {name: gel}\n";
  s.resolved_yaml = "study: {name: gel, seed: 7}\n";
  s.content_hash = "abc123";
  s.trials = 4;
  s.seed = 0xFFFFFFFFFFFFFFF0ULL;  // above INT64_MAX: checks the bit-exact round trip
  s.program_version = "0.1.0";
  s.git_revision = "deadbeef";
  s.host = "host";
  s.threads = 2;
  s.created_at = utc_now_iso8601();
  return s;
}

// "name type," for each column of `table`, in table order.
std::string table_columns(Database& db, const std::string& table) {
  Statement st(db, "SELECT name, type FROM pragma_table_info('" + table + "') ORDER BY cid");
  std::string out;
  while (st.step()) out += st.column_text(0) + " " + st.column_text(1) + ",";
  return out;
}

// The columns of `table` in a database made fresh at `dir`/fresh.sqlite: what an upgrade must reach.
std::string fresh_columns(const ScratchDir& dir, const std::string& table) {
  ResultsDb db(dir / "fresh.sqlite", ResultsDb::Open::kCreate);
  return table_columns(db.db(), table);
}

// Drops the sample columns that a later schema added (older files lack them).
template <std::size_t N>
void drop_sample_columns(Database& raw, const char* const (&columns)[N]) {
  for (const char* c : columns) raw.exec(std::string("ALTER TABLE sample DROP COLUMN ") + c);
}

// A fresh database at `p` made into one of schema `version`: the columns each later schema added
// are dropped and user_version set; the rows are the caller's.
void make_old_schema_file(const std::filesystem::path& p, int version) {
  { ResultsDb db(p, ResultsDb::Open::kCreate); }
  Database raw(p, Database::Mode::kReadWrite);
  if (version < 7)
    raw.exec(
        "DROP TABLE trial_parameter; ALTER TABLE trial DROP COLUMN handed_over_steps;"
        " ALTER TABLE step DROP COLUMN guard_score; ALTER TABLE step DROP COLUMN handed_over");
  if (version < 6) drop_sample_columns(raw, kSampleReferenceColumns);
  if (version < 5) drop_sample_columns(raw, kSampleGeometryColumns);
  if (version < 4) raw.exec("ALTER TABLE trial DROP COLUMN owner; ALTER TABLE trial DROP COLUMN heartbeat");
  if (version < 3) drop_sample_columns(raw, {"exec_dx", "exec_dy", "exec_dz", "exec_drx", "exec_dry", "exec_drz"});
  raw.exec("PRAGMA user_version = " + std::to_string(version));
}

// A schema-`version` file holding one sample row (`values`, in that schema's column order) opens
// upgraded: the sample columns are the fresh ones in their order, and the row matches `where`.
void expect_sample_row_upgraded(const ScratchDir& dir, int version, const std::string& values,
                                const std::string& where) {
  const std::string fresh = fresh_columns(dir, "sample");
  make_old_schema_file(dir / "r.sqlite", version);
  {
    Database raw(dir / "r.sqlite", Database::Mode::kReadWrite);
    raw.exec("PRAGMA foreign_keys = OFF");
    raw.exec("INSERT INTO sample VALUES (" + values + ")");
    EXPECT_NE(table_columns(raw, "sample"), fresh);  // guard: the columns are gone
  }
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_EQ(db.db().query_int("PRAGMA user_version"), kResultsSchemaVersion);
  EXPECT_EQ(table_columns(db.db(), "sample"), fresh);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM sample WHERE " + where), 1);
}

// Runs `child(k)` in `n` forked processes at once and expects each to exit 0 (its return value is
// the exit status; an exception is reported on stderr and fails it).
void expect_children_succeed(int n, const std::function<int(int)>& child) {
  std::vector<pid_t> kids;
  for (int k = 0; k < n; ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      try {
        _exit(child(k));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "child %d: %s\n", k, e.what());  // the parent's failure says why
        _exit(3);
      }
    }
    kids.push_back(pid);
  }
  for (pid_t pid : kids) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  }
}

std::string error_of(const std::filesystem::path& p, ResultsDb::Open mode) {
  try {
    ResultsDb db(p, mode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ResultsDb, CreatesSchemaWithOurIdsAndWal) {
  ScratchDir dir("store");
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate);
  EXPECT_EQ(db.db().query_int("PRAGMA application_id"), kResultsApplicationId);
  EXPECT_EQ(db.db().query_int("PRAGMA user_version"), kResultsSchemaVersion);
  EXPECT_EQ(db.db().query_int("PRAGMA foreign_keys"), 1);
  Statement jm(db.db(), "PRAGMA journal_mode");
  ASSERT_TRUE(jm.step());
  EXPECT_EQ(jm.column_text(0), "wal");
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM sqlite_schema WHERE name IN "
                              "('study','variant','trial','step','shape','variant_summary')"),
            6);
  EXPECT_FALSE(db.study().has_value());
}

TEST(ResultsDb, SchemaFileDeclaresTheVersionTheCodeChecks) {
  const std::regex version(R"(PRAGMA user_version\s*=\s*(\d+);)");
  const std::regex app(R"(PRAGMA application_id\s*=\s*(\d+);)");
  const std::string sql = kResultsSchemaSql;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(sql, m, version));
  EXPECT_EQ(std::stoi(m[1]), kResultsSchemaVersion);
  ASSERT_TRUE(std::regex_search(sql, m, app));
  EXPECT_EQ(std::stoll(m[1]), kResultsApplicationId);
}

TEST(ResultsDb, ReopensItsOwnFile) {
  ScratchDir dir("store");
  { ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate); }
  EXPECT_NO_THROW(ResultsDb(dir / "r.sqlite", ResultsDb::Open::kExisting));
  EXPECT_NO_THROW(ResultsDb(dir / "r.sqlite", ResultsDb::Open::kCreate));
}

TEST(ResultsDb, RefusesAMissingFileWhenExistingIsRequired) {
  ScratchDir dir("store");
  EXPECT_NE(error_of(dir / "nope.sqlite", ResultsDb::Open::kExisting).find("no such results database"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "nope.sqlite"));
}

TEST(ResultsDb, RefusesAFileThatIsNotSqlite) {
  ScratchDir dir("store");
  { std::ofstream(dir / "notes.sqlite") << "these are my notes, not a database, and they are long enough\n"; }
  const std::string e = error_of(dir / "notes.sqlite", ResultsDb::Open::kCreate);
  EXPECT_NE(e.find("not a SQLite database"), std::string::npos) << e;
  std::ifstream in(dir / "notes.sqlite");
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "these are my notes, not a database, and they are long enough");  // untouched
}

TEST(ResultsDb, RefusesASqliteFileOfAnotherProgram) {
  ScratchDir dir("store");
  {
    Database other(dir / "other.sqlite", Database::Mode::kReadWriteCreate);
    other.exec("CREATE TABLE t (x INTEGER); PRAGMA application_id = 42;");
  }
  const std::string e = error_of(dir / "other.sqlite", ResultsDb::Open::kCreate);
  EXPECT_NE(e.find("another program"), std::string::npos) << e;
  EXPECT_NE(e.find("0x0000002A"), std::string::npos) << e;
  // A foreign file without an application_id but with tables is refused too.
  {
    Database plain(dir / "plain.sqlite", Database::Mode::kReadWriteCreate);
    plain.exec("CREATE TABLE t (x INTEGER)");
  }
  EXPECT_NE(error_of(dir / "plain.sqlite", ResultsDb::Open::kCreate).find("another program"), std::string::npos);
}

TEST(ResultsDb, RefusesANewerSchema) {
  ScratchDir dir("store");
  { ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate); }
  {
    Database raw(dir / "r.sqlite", Database::Mode::kReadWrite);
    raw.exec("PRAGMA user_version = " + std::to_string(kResultsSchemaVersion + 1));
  }
  const std::string e = error_of(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_NE(e.find("newer needlesteer"), std::string::npos) << e;
}

TEST(ResultsDb, StudyAndVariantsRoundTrip) {
  ScratchDir dir("store");
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate);
  std::vector<VariantRecord> variants = {{0, 0, "iso", "iso-constraint", "{}", "controller: {kind: iso}\n"},
                                         {0, 1, "open", "open-loop", "{controller: {kind: open-loop}}", "x"}};
  const StudyRecord s = sample_study();
  db.insert_study(s, variants);
  EXPECT_GT(variants[0].id, 0);
  EXPECT_NE(variants[0].id, variants[1].id);
  const auto back = db.study();
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->name, s.name);
  EXPECT_EQ(back->resolved_yaml, s.resolved_yaml);
  EXPECT_EQ(back->content_hash, s.content_hash);
  EXPECT_EQ(back->seed, s.seed);
  EXPECT_EQ(back->trials, 4);
  EXPECT_FALSE(back->shard.has_value());
  const auto vs = db.variants();
  ASSERT_EQ(vs.size(), 2u);
  EXPECT_EQ(vs[1].name, "open");
  EXPECT_EQ(vs[1].overrides_yaml, "{controller: {kind: open-loop}}");
  EXPECT_THROW(db.insert_study(s, variants), InvariantError);  // one study per database
}

TEST(ResultsDb, PendingRowsAreAddedOnce) {
  ScratchDir dir("store");
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate);
  std::vector<VariantRecord> variants = {{0, 0, "a", "open-loop", "", ""}};
  db.insert_study(sample_study(), variants);
  db.add_pending({{{variants[0].id, 0}, 11}, {{variants[0].id, 1}, 12}});
  db.add_pending({{{variants[0].id, 1}, 12}, {{variants[0].id, 2}, 13}});
  const auto st = db.trial_statuses();
  ASSERT_EQ(st.size(), 3u);
  for (const auto& [key, status] : st) EXPECT_EQ(status, TrialStatus::kPending);
}

TEST(ResultsDb, UpgradesASchema2FileInPlaceAndRefusesSchema1) {
  ScratchDir dir("store");
  make_old_schema_file(dir / "r.sqlite", 2);
  {
    // One row in the schema-2 sample table (no executed-command columns).
    Database raw(dir / "r.sqlite", Database::Mode::kReadWrite);
    raw.exec("PRAGMA foreign_keys = OFF");
    raw.exec("INSERT INTO sample VALUES (7, 0, 1,2,3,4,5,6, 7,8,9,10,11,12,13,14, 15,16,17,18,19,20)");
  }
  {
    ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
    EXPECT_EQ(db.db().query_int("PRAGMA user_version"), kResultsSchemaVersion);
    EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM sample WHERE exec_dx IS NULL AND exec_drz IS NULL AND drz = 20"),
              1);
    EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM pragma_table_info('trial') WHERE name IN ('owner', 'heartbeat')"),
              2);
    EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM sample WHERE tip_x IS NULL AND entry_z IS NULL"), 1);
  }
  {
    Database raw(dir / "r.sqlite", Database::Mode::kReadWrite);
    raw.exec("PRAGMA user_version = 1");
  }
  EXPECT_NE(error_of(dir / "r.sqlite", ResultsDb::Open::kExisting).find("older"), std::string::npos);
}

// 3 -> 4 adds the claim columns to the trial table; a schema-4 file made fresh has the same
// trial columns in the same order (merge and the figures read columns by name, but a difference
// would mean the DDL and the upgrade disagree). Two processes opening one old file at once both
// succeed (the second finds it upgraded).
TEST(ResultsDb, UpgradesASchema3FileToTheClaimColumns) {
  ScratchDir dir("store");
  const std::string fresh = fresh_columns(dir, "trial");
  for (const char* name : {"a.sqlite", "b.sqlite"}) {
    make_old_schema_file(dir / name, 3);
    Database raw(dir / name, Database::Mode::kReadWrite);
    raw.exec(
        "INSERT INTO study (name, source_path, yaml, resolved_yaml, content_hash, trials, seed, program_version,"
        " git_revision, host, threads, created_at) VALUES ('s', 's', '', '', 'h', 1, 1, '', '', '', 1, '')");
    raw.exec(
        "INSERT INTO variant (study_id, idx, name, controller, overrides_yaml, resolved_yaml) VALUES (1, 0, 'v', 'c', "
        "'', '')");
    raw.exec("INSERT INTO trial (variant_id, trial_index, seed, status) VALUES (1, 0, 3, 'running')");
  }
  {
    ResultsDb db(dir / "a.sqlite", ResultsDb::Open::kExisting);
    EXPECT_EQ(db.db().query_int("PRAGMA user_version"), kResultsSchemaVersion);
    EXPECT_EQ(table_columns(db.db(), "trial"), fresh);
    const auto states = db.trial_states();
    ASSERT_EQ(states.size(), 1u);
    EXPECT_EQ(states.begin()->second.status, TrialStatus::kRunning);
    EXPECT_FALSE(states.begin()->second.owner.has_value());  // a crash's row: taken over at once
  }
  // Several processes upgrading one file at once.
  expect_children_succeed(3, [&](int) {
    ResultsDb db(dir / "b.sqlite", ResultsDb::Open::kExisting);
    return db.db().query_int("PRAGMA user_version") == kResultsSchemaVersion ? 0 : 2;
  });
  Database raw(dir / "b.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(table_columns(raw, "trial"), fresh);
}

// 4 -> 5 adds the needle-frame geometry to the sample table, NULL in the rows already there; the
// upgraded table has the fresh one's columns in its order (the recorder inserts by position).
TEST(ResultsDb, UpgradesASchema4FileToTheSampleGeometryColumns) {
  ScratchDir dir("store");
  const std::string fresh = fresh_columns(dir, "sample");
  EXPECT_NE(fresh.find("tip_x REAL,tip_y REAL,tip_z REAL,aim_x REAL,aim_y REAL,aim_z REAL,entry_x REAL"),
            std::string::npos)
      << fresh;
  expect_sample_row_upgraded(dir, 4, "7, 0, 1,2,3,4,5,6, 7,8,9,10,11,12,13,14, 15,16,17,18,19,20, 21,22,23,24,25,26",
                             "exec_drz = 26 AND tip_x IS NULL AND aim_y IS NULL AND entry_z IS NULL");
}

// 5 -> 6 adds the target step to the sample table, NULL in the rows already there, in the fresh
// table's column order.
TEST(ResultsDb, UpgradesASchema5FileToTheSampleReferenceColumns) {
  ScratchDir dir("store");
  const std::string fresh = fresh_columns(dir, "sample");
  EXPECT_NE(fresh.find("entry_z REAL,ref_dx REAL,ref_dy REAL,ref_dz REAL"), std::string::npos) << fresh;
  expect_sample_row_upgraded(dir, 5,
                             "7, 0, 1,2,3,4,5,6, 7,8,9,10,11,12,13,14, 15,16,17,18,19,20, 21,22,23,24,25,26,"
                             " 27,28,29,30,31,32,33,34,35",
                             "entry_z = 35 AND ref_dx IS NULL AND ref_dz IS NULL");
}

// 6 -> 7 adds the drawn values' table and the guard's columns (NULL in the rows already there),
// the step table's in the fresh one's column order (the recorder inserts steps by position).
TEST(ResultsDb, UpgradesASchema6FileToDrawnValuesAndTheGuardColumns) {
  ScratchDir dir("store");
  const std::string fresh_step = fresh_columns(dir, "step");
  const std::string fresh_trial = fresh_columns(dir, "trial");
  EXPECT_NE(fresh_step.find("solver_residual REAL,guard_score REAL,handed_over INTEGER"), std::string::npos)
      << fresh_step;
  make_old_schema_file(dir / "r.sqlite", 6);
  {
    Database raw(dir / "r.sqlite", Database::Mode::kReadWrite);
    EXPECT_NE(table_columns(raw, "step"), fresh_step);  // guard: the columns are gone
    raw.exec("PRAGMA foreign_keys = OFF");
    raw.exec("INSERT INTO trial (id, variant_id, trial_index, seed, status) VALUES (5, 1, 0, 9, 'done')");
    raw.exec("INSERT INTO step (trial_id, step, t) VALUES (5, 0, 0.0)");
  }
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_EQ(db.db().query_int("PRAGMA user_version"), kResultsSchemaVersion);
  EXPECT_EQ(table_columns(db.db(), "step"), fresh_step);
  EXPECT_EQ(table_columns(db.db(), "trial"), fresh_trial);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM step WHERE guard_score IS NULL AND handed_over IS NULL"), 1);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial WHERE handed_over_steps IS NULL"), 1);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM trial_parameter"), 0);
}

// Several processes creating one new database at once: one creates it, the others use it, and
// one study row results (insert_study_unless_present).
TEST(ResultsDb, ProcessesCreatingOneDatabaseAtOnceAgreeOnOneStudy) {
  ScratchDir dir("store");
  expect_children_succeed(4, [&](int) {
    ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kCreate);
    std::vector<VariantRecord> variants = {{0, 0, "a", "open-loop", "", ""}};
    const auto stored = db.insert_study_unless_present(sample_study(), variants);
    return stored && stored->content_hash != sample_study().content_hash ? 2 : 0;
  });
  ResultsDb db(dir / "r.sqlite", ResultsDb::Open::kExisting);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM study"), 1);
  EXPECT_EQ(db.db().query_int("SELECT COUNT(*) FROM variant"), 1);
}

}  // namespace
}  // namespace needlesteer::store
