#pragma once
// The shared event log of several nodes (docs/scale-out.md): every event is a row of the
// PostgreSQL `events` table with a sequence number, the SSE id. Job events are written by the
// store in the transaction of their change (pg_job_store); progress and machine events by
// append(), at once, in the publishing thread (so a node's events keep its order). A listener
// thread hears NOTIFY basso_events (the payload is only the newest number), reads the rows after
// the last one it delivered and hands them to the node's EventBus in order (a 250 ms poll covers
// a lost notification). The bus replays older gaps from the table (EventBus::subscribe_after).
// The listener also hears NOTIFY basso_commands naming this node and wakes the job manager's
// command loop.
//
// Order: every insert takes a transaction-level advisory lock before it draws its number
// (pg_events.h), so numbers commit in order and "rows after N" never skips one committed later
// with a smaller number. Rows older than an hour are pruned. Private to server/src; libpq stays
// in the .cpp files.

#include <functional>
#include <memory>
#include <string>

#include "basso/base/error.h"
#include "basso/server/event_bus.h"

namespace basso::server {

class PgEventLog {
 public:
  // Connects twice (appends, listener) to `url` and starts the bus at the table's newest number.
  static Result<std::unique_ptr<PgEventLog>> open(const std::string& url, const std::string& node,
                                                  EventBus& bus);
  ~PgEventLog();  // stop()
  PgEventLog(const PgEventLog&) = delete;
  PgEventLog& operator=(const PgEventLog&) = delete;

  // Writes one progress or machine event (its own transaction). Thread-safe.
  Result<void> append(const std::string& type, const std::string& data);
  // The listener thread; `commands` is called (on it, so it must only wake someone) when a
  // command for this node was stored.
  void start(std::function<void()> commands);
  // Joins the listener. Idempotent.
  void stop();

 private:
  struct Impl;
  explicit PgEventLog(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace basso::server
