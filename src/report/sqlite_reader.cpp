#include "report/sqlite_reader.hpp"
#include "core/layers.hpp"

#include <sqlite3.h>

#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace needlesteer::report {

SqliteReader::SqliteReader(const std::filesystem::path& file) : path_(file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string(), "no such database file");
  const int rc = sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file.string(), "cannot open database: " + msg);
  }
  sqlite3_busy_timeout(db_, 5000);  // the runner may be writing (WAL): wait, do not fail
  // Touch the schema now so that a file that is not SQLite fails here with a clear message.
  char* err = nullptr;
  if (sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file.string(), "not a readable SQLite database: " + msg);
  }
}

SqliteReader::~SqliteReader() { sqlite3_close(db_); }

SqliteStatement SqliteReader::prepare(std::string_view sql) const { return SqliteStatement(db_, sql); }

long long SqliteReader::scalar_int(std::string_view sql) const {
  auto st = prepare(sql);
  return st.step() ? st.int_at(0) : 0;
}

bool SqliteReader::has_table(std::string_view name) const {
  auto st = prepare("SELECT 1 FROM sqlite_master WHERE type IN ('table','view') AND name = ?1");
  st.bind(1, name);
  return st.step();
}

std::vector<std::string> SqliteReader::columns(std::string_view table) const {
  std::vector<std::string> out;
  auto st = prepare("SELECT name FROM pragma_table_info(?1)");
  st.bind(1, table);
  while (st.step()) out.push_back(st.text_at(0));
  return out;
}

SqliteStatement::SqliteStatement(sqlite3* db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    throw std::runtime_error(std::string("SQL error: ") + sqlite3_errmsg(db) + " in: " + std::string(sql));
}

SqliteStatement::~SqliteStatement() { sqlite3_finalize(stmt_); }

SqliteStatement::SqliteStatement(SqliteStatement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }

SqliteStatement& SqliteStatement::bind(int index, long long v) {
  sqlite3_bind_int64(stmt_, index, v);
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, std::string_view v) {
  sqlite3_bind_text(stmt_, index, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw std::runtime_error(std::string("SQL error: ") + sqlite3_errmsg(db_));
}

void SqliteStatement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool SqliteStatement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
long long SqliteStatement::int_at(int col) const { return sqlite3_column_int64(stmt_, col); }

double SqliteStatement::real_at(int col) const {
  return is_null(col) ? std::numeric_limits<double>::quiet_NaN() : sqlite3_column_double(stmt_, col);
}

std::string SqliteStatement::text_at(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}

std::vector<unsigned char> SqliteStatement::blob_at(int col) const {
  const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::vector<unsigned char>(p, p + n) : std::vector<unsigned char>();
}

}  // namespace needlesteer::report
