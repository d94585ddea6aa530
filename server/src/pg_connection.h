#pragma once
// A libpq connection for the PostgreSQL job store (pg_job_store.cpp): RAII results, text-mode
// parameters, errors as Result. Private to the server library; libpq stays out of public headers.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <libpq-fe.h>

#include "basso/base/error.h"

namespace basso::server::pg {

// The database's clock in Unix ms: leases and heartbeats use one clock for every node.
inline constexpr const char* now_ms = "(extract(epoch from clock_timestamp()) * 1000)::bigint";

// One query result; rows are read as text.
class Rows {
 public:
  explicit Rows(PGresult* r) : r_(r, PQclear) {}
  int size() const { return PQntuples(r_.get()); }
  bool null(int row, int col) const { return PQgetisnull(r_.get(), row, col) != 0; }
  std::string text(int row, int col) const { return PQgetvalue(r_.get(), row, col); }
  std::int64_t int64(int row, int col) const {
    return null(row, col) ? 0 : std::stoll(text(row, col));
  }
  double real(int row, int col) const { return null(row, col) ? 0.0 : std::stod(text(row, col)); }
  std::int64_t affected() const;  // rows an INSERT/UPDATE/DELETE touched

 private:
  std::shared_ptr<PGresult> r_;
};

// A parameter: text, or SQL NULL.
using Param = std::optional<std::string>;

// One NOTIFY this connection heard (it LISTENs to `channel`).
struct Notification {
  std::string channel, payload;
};

class Connection {
 public:
  static Result<std::unique_ptr<Connection>> open(const std::string& url);
  ~Connection() { PQfinish(conn_); }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs one statement with $1.. parameters. A unique violation is ErrorCode::conflict (with
  // the constraint's name in the message), anything else io_error with the server's message.
  Result<Rows> exec(const std::string& sql, const std::vector<Param>& params = {});
  // Several statements without parameters (the schema).
  Result<void> script(const std::string& sql);
  void rollback() { (void)exec("ROLLBACK"); }
  // The notifications of the channels this connection LISTENs to, waiting up to `timeout` for
  // the first; empty after the timeout; io_error when the connection is lost (LISTEN again after
  // the next exec() reconnects).
  Result<std::vector<Notification>> notifications(std::chrono::milliseconds timeout);

 private:
  explicit Connection(PGconn* c) : conn_(c) {}
  PGconn* conn_ = nullptr;
};

}  // namespace basso::server::pg
