#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "engine/core/status.h"

namespace heed {

// A thin RAII handle on one SQLite connection (Debian's libsqlite3). Every
// failure comes back as a Status naming the database file and SQLite's own
// reason, so a session that cannot be written or read says where and why.
class SqliteDb {
 public:
  SqliteDb() = default;
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  // Opens `path`; `create` allows making a new file, `read_only` opens it
  // without write access (a session on a read-only medium can still be read).
  Status Open(const std::string& path, bool create, bool read_only);
  void Close();
  bool is_open() const { return db_ != nullptr; }
  // Runs one or more statements without results.
  Status Exec(const std::string& sql);
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  // "PATH: what: SQLite's reason".
  Status Error(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// One prepared statement; Bind* take 1-based indices as SQLite does.
class SqliteStatement {
 public:
  SqliteStatement(const SqliteDb& db, const std::string& sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  // False when the SQL did not prepare (status() says why).
  bool ok() const { return stmt_ != nullptr; }
  const Status& status() const { return status_; }
  void Bind(int index, int64_t value);
  void Bind(int index, double value);
  void Bind(int index, const std::string& value);
  void BindNull(int index);
  // Steps once: true with a row, false when done or on error (status()).
  bool Step();
  // Runs to completion and resets for the next binding.
  Status Run();
  void Reset();
  int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;
  bool IsNull(int column) const;

 private:
  const SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
  Status status_;
};

}  // namespace heed
