#pragma once
// A thin RAII layer over the SQLite C API: one connection, prepared
// statements, and errors as values. Only the store uses it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace mhm::store {

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const std::string& sql);  // throws std::logic_error on bad SQL (misuse)
  ~Statement();
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&& o) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, double v);
  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, const std::vector<std::int64_t>& blob);
  Statement& bind_null(int i);
  // Steps once: true while a row is available. Errors end the step with the
  // connection's error text in error().
  bool step();
  // Runs to the end and resets: for INSERT, UPDATE, DELETE.
  bool run();
  void reset();

  std::int64_t integer(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  std::vector<std::int64_t> blob(int col) const;
  bool is_null(int col) const;
  const std::string& error() const { return error_; }

 private:
  sqlite3* db_{nullptr};
  sqlite3_stmt* stmt_{nullptr};
  std::string error_;
};

class Database {
 public:
  // Opens (creating) the file; nullopt with `error` set on failure.
  static std::optional<Database> open(const std::string& path, std::string& error);
  ~Database();
  Database(Database&& o) noexcept;
  Database& operator=(Database&& o) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs one or more statements; the error text, or nullopt.
  std::optional<std::string> exec(const std::string& sql);
  Statement prepare(const std::string& sql) const { return Statement(db_, sql); }
  std::string last_error() const;

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  sqlite3* db_{nullptr};
};

}  // namespace mhm::store
