#pragma once
#include "core/layers.hpp"
// Read-only access to a results database through the raw SQLite C API: a small RAII wrapper
// (the report layer only reads; the store layer owns writing).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace needlesteer::report {

class SqliteStatement;

/// A database opened read-only. Throws InputError when the file is missing or not SQLite.
class SqliteReader {
 public:
  explicit SqliteReader(const std::filesystem::path& file);
  ~SqliteReader();
  SqliteReader(const SqliteReader&) = delete;
  SqliteReader& operator=(const SqliteReader&) = delete;

  SqliteStatement prepare(std::string_view sql) const;
  /// First column of the first row of `sql` as an integer (0 when there is no row).
  long long scalar_int(std::string_view sql) const;
  bool has_table(std::string_view name) const;
  /// Column names of a table (PRAGMA table_info), empty if the table is absent.
  std::vector<std::string> columns(std::string_view table) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

/// A prepared statement; step() advances to the next row.
class SqliteStatement {
 public:
  SqliteStatement(sqlite3* db, std::string_view sql);
  ~SqliteStatement();
  SqliteStatement(SqliteStatement&& o) noexcept;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  SqliteStatement& operator=(SqliteStatement&&) = delete;

  SqliteStatement& bind(int index, long long v);  // 1-based, as in SQLite
  SqliteStatement& bind(int index, std::string_view v);
  /// True while a row is available.
  bool step();
  void reset();

  bool is_null(int col) const;
  long long int_at(int col) const;
  /// NaN for NULL.
  double real_at(int col) const;
  std::string text_at(int col) const;
  std::vector<unsigned char> blob_at(int col) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace needlesteer::report
