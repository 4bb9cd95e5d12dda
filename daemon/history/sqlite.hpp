// SPDX-License-Identifier: Apache-2.0
#pragma once
// A thin RAII layer over SQLite's C API (Debian: libsqlite3-dev): a connection and a prepared
// statement. Every failure throws HistoryError naming the database file and SQLite's message.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace torsion::daemon::history {

class HistoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Database {
 public:
  enum class Mode { read_write_create, read_only };
  // read_only never creates the file: a missing one throws "no history database at PATH".
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(std::string_view sql);
  // The first column of the first row of `sql` as an integer (PRAGMAs, counts); 0 when no row.
  [[nodiscard]] std::int64_t scalar(std::string_view sql);
  [[nodiscard]] std::string scalar_text(std::string_view sql);
  // Ends an open transaction without committing; nothing when none is open (SQLite may already
  // have rolled back after the error that brought the caller here).
  void rollback() noexcept;
  [[nodiscard]] sqlite3* handle() noexcept { return db_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  // "<path>: <what>: <SQLite's last message>".
  [[nodiscard]] HistoryError error(std::string_view what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based. A non-finite double binds as NULL.
  void bind(int index, double value);
  void bind(int index, std::int64_t value);
  void bind(int index, std::string_view text);
  void bind_null(int index);
  // true: a row is ready; false: done. Throws on an error.
  bool step();
  void reset() noexcept;  // ready to bind and step again (bindings kept)

  [[nodiscard]] int columns() const noexcept;
  [[nodiscard]] const char* column_name(int i) const noexcept;
  enum class Type : std::uint8_t { integer, real, text, blob, null };
  [[nodiscard]] Type type(int i) const noexcept;
  [[nodiscard]] bool is_null(int i) const noexcept;
  [[nodiscard]] bool is_integer(int i) const noexcept;
  [[nodiscard]] bool is_text(int i) const noexcept;
  [[nodiscard]] std::int64_t integer(int i) const noexcept;
  [[nodiscard]] double real(int i) const noexcept;
  [[nodiscard]] std::string_view text(int i) const noexcept;

 private:
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace torsion::daemon::history
