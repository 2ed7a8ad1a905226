// SPDX-License-Identifier: MIT
// SQLite behind RAII handles, set up the way service.md asks of every connection: WAL,
// busy_timeout, synchronous=FULL, foreign_keys=ON; BEGIN IMMEDIATE for every transaction that
// may write; the numbered migrations of schema/migrations applied at start-up and recorded in
// PRAGMA user_version. One Db per thread.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rollsim::server {

class Db {
 public:
  // Opens (creating) the file; throws std::runtime_error naming it, std::invalid_argument if it
  // is on a network filesystem (require_local_database).
  explicit Db(const std::string& path, int busy_timeout_ms = 10000);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  // Runs statements without results (pragmas, DDL); throws with SQLite's message.
  void exec(std::string_view sql);
  std::int64_t last_insert_id() const { return sqlite3_last_insert_rowid(db_); }
  int changes() const { return sqlite3_changes(db_); }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A prepared statement; bind(i, ...) counts from 1 like SQLite. NaN binds as NULL (SQLite's
// rule), so optional values are the way to store "none".
class Statement {
 public:
  Statement(Db& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, std::nullptr_t);
  template <typename T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind(i, nullptr);
  }

  // One step: true while there is a row; throws with SQLite's message on an error.
  bool step();
  // Steps to the end (a statement without rows); returns the rows changed.
  int run();
  void reset();

  bool is_null(int col) const;
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  std::optional<std::int64_t> opt_int64(int col) const;
  std::optional<double> opt_real(int col) const;
  std::optional<std::string> opt_text(int col) const;

 private:
  Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT; rolled back if not committed (an exception on the way).
class Transaction {
 public:
  explicit Transaction(Db& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Db& db_;
  bool open_ = true;
};

// Applies the migrations newer than PRAGMA user_version, each in its own transaction, and
// returns the version reached. A database newer than this build is refused.
int migrate(Db& db);

// Unix time in seconds.
double now_s();

}  // namespace rollsim::server
