#pragma once
#include "core/layers.hpp"
// Thin RAII wrappers over the SQLite C API: a connection, a prepared statement, a transaction.
// Errors become StoreError (an I/O or database failure: exit code 1), carrying SQLite's message
// and the database path. NaN doubles are stored as NULL (SQLite's own rule) and read back as NaN.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace needlesteer::store {

/// A database or file-system failure (not bad user input).
class StoreError : public std::runtime_error {
 public:
  StoreError(const std::string& what, int sqlite_code) : std::runtime_error(what), code_(sqlite_code) {}
  /// The primary SQLite result code (SQLITE_NOTADB, SQLITE_CONSTRAINT, ...).
  int code() const { return code_; }

 private:
  int code_;
};

class Database;

/// A prepared statement. Bind indices are 1-based (SQLite), column indices 0-based.
class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&&) = delete;

  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Statement& bind_blob(int i, const void* data, int bytes);
  Statement& bind_null(int i);
  Statement& bind(int i, const std::optional<std::string>& v) { return v ? bind(i, *v) : bind_null(i); }

  /// Advances one row: true while a row is available, false when done.
  bool step();
  /// Runs a statement that returns no rows (or ignores them) and resets it for reuse.
  void run();
  /// Resets for re-execution and clears the bindings.
  void reset();

  bool is_null(int col) const;
  double column_double(int col) const;  // NaN for NULL
  std::int64_t column_int(int col) const;
  std::string column_text(int col) const;  // "" for NULL
  std::optional<std::string> column_optional_text(int col) const;
  int column_count() const;
  std::string column_name(int col) const;

 private:
  Database* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// One connection. Not thread-safe: use one per thread (the store has one writer thread).
class Database {
 public:
  enum class Mode { kReadWrite, kReadWriteCreate };
  Database(const std::filesystem::path& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements without results.
  void exec(std::string_view sql);
  /// The first column of the first row of a query (an integer), e.g. a PRAGMA or COUNT(*).
  std::int64_t query_int(std::string_view sql);
  std::int64_t last_insert_rowid() const;

  sqlite3* handle() { return db_; }
  const std::filesystem::path& path() const { return path_; }
  /// Throws StoreError for a failed SQLite call `rc`, naming the database and `context`.
  [[noreturn]] void fail(int rc, std::string_view context) const;

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

/// BEGIN IMMEDIATE ... COMMIT; rolls back when destroyed without commit() (an exception).
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace needlesteer::store
