#include "store/results_db.hpp"
#include "core/layers.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <thread>

#include "core/error.hpp"
#include "needlesteer/results_schema.hpp"

namespace needlesteer::store {
namespace {

Database::Mode db_mode(const std::filesystem::path& path, ResultsDb::Open mode) {
  if (mode == ResultsDb::Open::kExisting && !std::filesystem::exists(path))
    throw InputError(path.string(), "no such results database");
  return mode == ResultsDb::Open::kCreate ? Database::Mode::kReadWriteCreate : Database::Mode::kReadWrite;
}

// SQLite opens anything lazily; the first read tells whether the file is a database at all.
std::int64_t read_pragma(Database& db, const char* sql) {
  try {
    return db.query_int(sql);
  } catch (const StoreError& e) {
    if (e.code() == SQLITE_NOTADB)
      throw InputError(db.path().string(), "not a SQLite database (and so not a needlesteer results database)");
    throw;
  }
}

/// PRAGMA journal_mode = WAL needs the file to itself for a moment and, unlike other statements,
/// does not wait in SQLite's busy handler: while another process holds a read snapshot (its
/// schema check below) it fails with SQLITE_BUSY at once (the concurrent-creation test failed 2
/// runs in 150 beside a study; 0 in 300 with this). So it waits here as the busy timeout would.
void use_wal(Database& db) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    try {
      db.exec("PRAGMA journal_mode = WAL");
      return;
    } catch (const StoreError& e) {
      if (e.code() != SQLITE_BUSY || std::chrono::steady_clock::now() > give_up) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void configure_connection(Database& db) {
  sqlite3_busy_timeout(db.handle(), 10000);
  db.exec("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;");
}

ResultsDb::ResultsDb(const std::filesystem::path& path, Open mode) : db_(path, db_mode(path, mode)) {
  sqlite3_busy_timeout(db_.handle(), 10000);
  // Several processes may open one file at once (a new database, an old schema): creating and
  // upgrading check again inside their write transaction and then start over.
  for (;;) {
    // One read snapshot for the three: read one by one, another process's creation could commit
    // between them (application_id 0 read before it, its tables after: "another program").
    db_.exec("BEGIN");
    std::int64_t app_id = 0, version = 0, objects = 0;
    try {
      app_id = read_pragma(db_, "PRAGMA application_id");
      version = read_pragma(db_, "PRAGMA user_version");
      objects = read_pragma(db_, "SELECT COUNT(*) FROM sqlite_schema");
    } catch (...) {
      sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
    db_.exec("COMMIT");
    if (app_id == 0 && version == 0 && objects == 0) {
      if (mode == Open::kExisting)
        throw InputError(path.string(), "empty SQLite file, not a needlesteer results database");
      use_wal(db_);
      Transaction tx(db_);
      if (db_.query_int("SELECT COUNT(*) FROM sqlite_schema") != 0) continue;  // another process made it
      db_.exec(kResultsSchemaSql);
      tx.commit();
      continue;
    }
    if (app_id != kResultsApplicationId) {
      char hex[32];
      std::snprintf(hex, sizeof hex, "0x%08llX", static_cast<unsigned long long>(app_id));
      throw InputError(path.string(), std::string("a SQLite file of another program (application_id ") + hex +
                                          "), not a needlesteer results database");
    }
    if (version > kResultsSchemaVersion)
      throw InputError(path.string(), "written by a newer needlesteer (results schema " + std::to_string(version) +
                                          "; this program reads up to " + std::to_string(kResultsSchemaVersion) +
                                          "): use a newer needlesteer or another --db");
    if (version == kResultsSchemaVersion) break;
    if (version < 2)
      throw InputError(path.string(), "results schema " + std::to_string(version) + " is older than " +
                                          std::to_string(kResultsSchemaVersion) + " and cannot be read");
    Transaction tx(db_);
    if (db_.query_int("PRAGMA user_version") != version) continue;  // another process upgraded it
    if (version == 2) {
      // 2 -> 3: the executed command of relabelled samples (NULL in older rows: they were not).
      for (const char* c : {"exec_dx", "exec_dy", "exec_dz", "exec_drx", "exec_dry", "exec_drz"})
        db_.exec(std::string("ALTER TABLE sample ADD COLUMN ") + c + " REAL");
    } else if (version == 3) {
      // 3 -> 4: trial claims (NULL: nobody holds the trial).
      db_.exec("ALTER TABLE trial ADD COLUMN owner TEXT");
      db_.exec("ALTER TABLE trial ADD COLUMN heartbeat REAL");
    } else if (version == 4) {
      // 4 -> 5: the needle-frame geometry of samples (NULL in older rows: not recorded).
      for (const char* c : kSampleGeometryColumns)
        db_.exec(std::string("ALTER TABLE sample ADD COLUMN ") + c + " REAL");
    } else if (version == 5) {
      // 5 -> 6: the virtual target's motion over the step (NULL in older rows: not recorded).
      for (const char* c : kSampleReferenceColumns)
        db_.exec(std::string("ALTER TABLE sample ADD COLUMN ") + c + " REAL");
    } else {
      // 6 -> 7: drawn values (older trials drew none) and the guard (NULL: unguarded).
      db_.exec(
          "CREATE TABLE trial_parameter (trial_id INTEGER NOT NULL REFERENCES trial(id) ON DELETE CASCADE,"
          " key TEXT NOT NULL, value REAL NOT NULL, PRIMARY KEY (trial_id, key)) STRICT, WITHOUT ROWID");
      db_.exec("ALTER TABLE trial ADD COLUMN handed_over_steps INTEGER");
      db_.exec("ALTER TABLE step ADD COLUMN guard_score REAL");
      db_.exec("ALTER TABLE step ADD COLUMN handed_over INTEGER");
    }
    db_.exec("PRAGMA user_version = " + std::to_string(version + 1));
    tx.commit();
  }
  use_wal(db_);
  configure_connection(db_);
}

std::optional<StudyRecord> ResultsDb::study() {
  Statement st(db_,
               "SELECT name, source_path, yaml, resolved_yaml, content_hash, trials, seed, program_version,"
               " git_revision, host, threads, shard, created_at, started_at, finished_at FROM study ORDER BY id");
  if (!st.step()) return std::nullopt;
  StudyRecord s;
  s.name = st.column_text(0);
  s.source_path = st.column_text(1);
  s.yaml = st.column_text(2);
  s.resolved_yaml = st.column_text(3);
  s.content_hash = st.column_text(4);
  s.trials = static_cast<int>(st.column_int(5));
  s.seed = seed_from_db(st.column_int(6));
  s.program_version = st.column_text(7);
  s.git_revision = st.column_text(8);
  s.host = st.column_text(9);
  s.threads = static_cast<int>(st.column_int(10));
  s.shard = st.column_optional_text(11);
  s.created_at = st.column_text(12);
  s.started_at = st.column_optional_text(13);
  s.finished_at = st.column_optional_text(14);
  if (st.step()) throw InputError(db_.path().string(), "holds more than one study; one study per database");
  return s;
}

std::vector<VariantRecord> ResultsDb::variants() {
  Statement st(db_, "SELECT id, idx, name, controller, overrides_yaml, resolved_yaml FROM variant ORDER BY idx");
  std::vector<VariantRecord> out;
  while (st.step())
    out.push_back({st.column_int(0), static_cast<int>(st.column_int(1)), st.column_text(2), st.column_text(3),
                   st.column_text(4), st.column_text(5)});
  return out;
}

void ResultsDb::insert_study(const StudyRecord& s, std::vector<VariantRecord>& variants) {
  NS_CHECK(!insert_study_unless_present(s, variants).has_value(), "insert_study: the database already holds a study");
}

std::optional<StudyRecord> ResultsDb::insert_study_unless_present(const StudyRecord& s,
                                                                  std::vector<VariantRecord>& variants) {
  Transaction tx(db_);
  if (auto stored = study()) return stored;
  Statement st(db_,
               "INSERT INTO study (name, source_path, yaml, resolved_yaml, content_hash, trials, seed,"
               " program_version, git_revision, host, threads, shard, created_at, started_at, finished_at)"
               " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)");
  st.bind(1, s.name).bind(2, s.source_path).bind(3, s.yaml).bind(4, s.resolved_yaml).bind(5, s.content_hash);
  st.bind(6, s.trials).bind(7, seed_to_db(s.seed)).bind(8, s.program_version).bind(9, s.git_revision);
  st.bind(10, s.host).bind(11, s.threads).bind(12, s.shard).bind(13, s.created_at).bind(14, s.started_at);
  st.bind(15, s.finished_at);
  st.run();
  const std::int64_t study_id = db_.last_insert_rowid();
  Statement vs(db_,
               "INSERT INTO variant (study_id, idx, name, controller, overrides_yaml, resolved_yaml)"
               " VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  for (VariantRecord& v : variants) {
    vs.bind(1, study_id).bind(2, v.idx).bind(3, v.name).bind(4, v.controller).bind(5, v.overrides_yaml);
    vs.bind(6, v.resolved_yaml);
    vs.run();
    v.id = db_.last_insert_rowid();
  }
  tx.commit();
  return std::nullopt;
}

void ResultsDb::begin_run(int threads, const std::string& host) {
  Statement st(db_, "UPDATE study SET threads = ?1, host = ?2, started_at = ?3, finished_at = NULL");
  st.bind(1, threads).bind(2, host).bind(3, utc_now_iso8601());
  st.run();
}

void ResultsDb::finish_run() {
  Statement st(db_, "UPDATE study SET finished_at = ?1");
  st.bind(1, utc_now_iso8601());
  st.run();
}

std::map<TrialKey, TrialStatus> ResultsDb::trial_statuses() {
  std::map<TrialKey, TrialStatus> out;
  for (const auto& [key, state] : trial_states()) out.emplace_hint(out.end(), key, state.status);
  return out;
}

std::map<TrialKey, TrialState> ResultsDb::trial_states() {
  Statement st(db_, "SELECT variant_id, trial_index, status, owner, heartbeat FROM trial");
  std::map<TrialKey, TrialState> out;
  while (st.step()) {
    const auto status = trial_status_from_string(st.column_text(2));
    NS_CHECK(status.has_value(), "unknown trial status in the database");
    out[{st.column_int(0), static_cast<int>(st.column_int(1))}] = {*status, st.column_optional_text(3),
                                                                   st.column_double(4)};
  }
  return out;
}

void ResultsDb::add_pending(const std::vector<std::pair<TrialKey, std::uint64_t>>& trials_with_seed) {
  Transaction tx(db_);
  Statement st(db_,
               "INSERT INTO trial (variant_id, trial_index, seed, status) VALUES (?1, ?2, ?3, 'pending')"
               " ON CONFLICT (variant_id, trial_index) DO NOTHING");
  for (const auto& [key, seed] : trials_with_seed) {
    st.bind(1, key.variant_id).bind(2, key.trial_index).bind(3, seed_to_db(seed));
    st.run();
  }
  tx.commit();
}

}  // namespace needlesteer::store
