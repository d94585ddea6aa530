#pragma once
// One row of the shared `events` table (pg_event_log.h, docs/scale-out.md), inside the caller's
// transaction: the transaction-level advisory lock is taken before the number is drawn, so
// numbers commit in order (the lock is the last one any transaction takes: no deadlock), and the
// NOTIFY carrying the number goes out at COMMIT. Private to server/src.

#include <string>

#include "pg_connection.h"

namespace basso::server::pg_events {

inline constexpr const char* lock_sql = "SELECT pg_advisory_xact_lock(1718)";

// Inside a transaction: the event's number.
inline Result<std::int64_t> insert(pg::Connection& db, const std::string& type,
                                   const std::string& data) {
  if (auto l = db.exec(lock_sql); !l) return std::unexpected(l.error());
  auto r = db.exec(std::string("INSERT INTO events(type, data, at_ms) VALUES($1, $2, ") +
                       pg::now_ms + ") RETURNING seq",
                   {type, data});
  if (!r) return std::unexpected(r.error());
  if (auto n = db.exec("SELECT pg_notify('basso_events', $1)", {r->text(0, 0)}); !n)
    return std::unexpected(n.error());
  return r->int64(0, 0);
}

}  // namespace basso::server::pg_events
