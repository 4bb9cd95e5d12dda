// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/sqlite.hpp"

#include <sqlite3.h>
#include <sys/stat.h>

#include <cmath>

namespace torsion::daemon::history {

Database::Database(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::read_only) {
    struct stat st{};
    if (::stat(path.c_str(), &st) != 0) throw HistoryError("no history database at " + path);
  }
  const int flags = mode == Mode::read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw HistoryError(path + ": cannot open: " + message);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() { sqlite3_close(db_); }

HistoryError Database::error(std::string_view what) const {
  return HistoryError(path_ + ": " + std::string(what) + ": " + sqlite3_errmsg(db_));
}

void Database::exec(std::string_view sql) {
  const std::string text(sql);
  char* message = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message != nullptr ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw HistoryError(path_ + ": " + why + " (in: " + text.substr(0, 80) + ")");
  }
}

std::int64_t Database::scalar(std::string_view sql) {
  Statement s(*this, sql);
  return s.step() ? s.integer(0) : 0;
}

std::string Database::scalar_text(std::string_view sql) {
  Statement s(*this, sql);
  return s.step() ? std::string(s.text(0)) : std::string();
}

void Database::rollback() noexcept {
  if (sqlite3_get_autocommit(db_) == 0) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

Statement::Statement(Database& db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    throw db.error("cannot prepare \"" + std::string(sql.substr(0, 80)) + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::bind(int index, double value) {
  if (!std::isfinite(value)) return bind_null(index);
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) throw db_.error("bind");
}

void Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) throw db_.error("bind");
}

void Statement::bind(int index, std::string_view text) {
  if (sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    throw db_.error("bind");
}

void Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) throw db_.error("bind");
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const HistoryError e = db_.error("step");
  sqlite3_reset(stmt_);
  throw e;
}

void Statement::reset() noexcept { sqlite3_reset(stmt_); }

int Statement::columns() const noexcept { return sqlite3_column_count(stmt_); }
const char* Statement::column_name(int i) const noexcept { return sqlite3_column_name(stmt_, i); }
Statement::Type Statement::type(int i) const noexcept {
  switch (sqlite3_column_type(stmt_, i)) {
    case SQLITE_INTEGER: return Type::integer;
    case SQLITE_FLOAT: return Type::real;
    case SQLITE_TEXT: return Type::text;
    case SQLITE_BLOB: return Type::blob;
    default: return Type::null;
  }
}

bool Statement::is_null(int i) const noexcept { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
bool Statement::is_integer(int i) const noexcept { return sqlite3_column_type(stmt_, i) == SQLITE_INTEGER; }
bool Statement::is_text(int i) const noexcept { return sqlite3_column_type(stmt_, i) == SQLITE_TEXT; }
std::int64_t Statement::integer(int i) const noexcept { return sqlite3_column_int64(stmt_, i); }
double Statement::real(int i) const noexcept { return sqlite3_column_double(stmt_, i); }

std::string_view Statement::text(int i) const noexcept {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
  return p == nullptr ? std::string_view() : std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)));
}

}  // namespace torsion::daemon::history
