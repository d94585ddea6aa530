#include "pg_connection.h"

#include <poll.h>

namespace basso::server::pg {

std::int64_t Rows::affected() const {
  const char* n = PQcmdTuples(r_.get());
  return n && *n ? std::stoll(n) : 0;
}

Result<std::unique_ptr<Connection>> Connection::open(const std::string& url) {
  PGconn* c = PQconnectdb(url.c_str());
  if (!c) return fail(ErrorCode::io_error, "cannot connect to PostgreSQL: out of memory");
  if (PQstatus(c) != CONNECTION_OK) {
    std::string msg = PQerrorMessage(c);
    PQfinish(c);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    Error e{ErrorCode::io_error, "cannot connect to PostgreSQL: " + msg};
    e.field = "store.url";
    return std::unexpected(e);
  }
  PQsetNoticeProcessor(
      c, [](void*, const char*) {}, nullptr);  // "already exists" notices
  return std::unique_ptr<Connection>(new Connection(c));
}

Result<Rows> Connection::exec(const std::string& sql, const std::vector<Param>& params) {
  if (PQstatus(conn_) != CONNECTION_OK) PQreset(conn_);  // one reconnect after a lost server
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const auto& p : params) values.push_back(p ? p->c_str() : nullptr);
  PGresult* r = PQexecParams(conn_, sql.c_str(), static_cast<int>(values.size()), nullptr,
                             values.data(), nullptr, nullptr, 0);
  const auto status = PQresultStatus(r);
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return Rows(r);
  const char* state = PQresultErrorField(r, PG_DIAG_SQLSTATE);
  const char* constraint = PQresultErrorField(r, PG_DIAG_CONSTRAINT_NAME);
  std::string msg = r ? PQresultErrorMessage(r) : PQerrorMessage(conn_);
  const bool unique = state && std::string(state) == "23505";
  const std::string name = constraint ? constraint : "";
  PQclear(r);
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  if (unique) return fail(ErrorCode::conflict, "PostgreSQL refused a duplicate (" + name + ")");
  return fail(ErrorCode::io_error, "PostgreSQL: " + msg);
}

Result<void> Connection::script(const std::string& sql) {
  PGresult* r = PQexec(conn_, sql.c_str());
  const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK;
  std::string msg = ok ? "" : PQresultErrorMessage(r);
  PQclear(r);
  if (!ok) return fail(ErrorCode::io_error, "PostgreSQL schema: " + msg);
  return {};
}

Result<std::vector<Notification>> Connection::notifications(std::chrono::milliseconds timeout) {
  std::vector<Notification> out;
  const auto take = [&] {
    while (PGnotify* n = PQnotifies(conn_)) {
      out.push_back({n->relname, n->extra ? n->extra : ""});
      PQfreemem(n);
    }
  };
  take();  // heard during the last exec()
  if (!out.empty()) return out;
  const int fd = PQsocket(conn_);
  if (fd < 0 || PQstatus(conn_) != CONNECTION_OK)
    return fail(ErrorCode::io_error, "PostgreSQL: the connection is lost");
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) < 0) return out;  // EINTR: nothing yet
  if (PQconsumeInput(conn_) == 0)
    return fail(ErrorCode::io_error, std::string("PostgreSQL: ") + PQerrorMessage(conn_));
  take();
  return out;
}

}  // namespace basso::server::pg
