// The shared event log on PostgreSQL (pg_event_log.h, docs/scale-out.md).
#include "pg_event_log.h"

#include <algorithm>
#include <mutex>
#include <thread>

#include "pg_connection.h"
#include "pg_events.h"

namespace basso::server {

using namespace std::chrono_literals;

namespace {

constexpr const char* prune_sql =
    "DELETE FROM events WHERE at_ms < (extract(epoch from clock_timestamp()) * 1000)::bigint - "
    "3600000";

std::vector<Event> read_events(const pg::Rows& r) {
  std::vector<Event> out;
  out.reserve(static_cast<std::size_t>(r.size()));
  for (int i = 0; i < r.size(); ++i)
    out.push_back({static_cast<std::uint64_t>(r.int64(i, 0)), r.text(i, 1), r.text(i, 2)});
  return out;
}

}  // namespace

struct PgEventLog::Impl {
  std::unique_ptr<pg::Connection> writer_db, listener_db;
  std::string node;
  EventBus& bus;
  std::function<void()> commands;

  std::mutex writer_mutex;  // writer_db: appends and the bus's replays
  std::chrono::steady_clock::time_point last_prune = std::chrono::steady_clock::now();
  std::mutex mutex;  // stopping
  bool stopping = false;
  std::thread listener;

  Impl(std::unique_ptr<pg::Connection> w, std::unique_ptr<pg::Connection> l, std::string n,
       EventBus& b)
      : writer_db(std::move(w)), listener_db(std::move(l)), node(std::move(n)), bus(b) {}

  // Stored events with after < seq < before (EventBus::ReplaySource).
  std::vector<Event> replay(std::uint64_t after, std::uint64_t before) {
    std::lock_guard lock(writer_mutex);
    auto r = writer_db->exec(
        "SELECT seq, type, data FROM events WHERE seq > $1 AND seq < $2 ORDER BY seq DESC "
        "LIMIT $3",
        {std::to_string(after), std::to_string(before), std::to_string(EventBus::max_replay)});
    if (!r) return {};
    auto out = read_events(*r);
    std::reverse(out.begin(), out.end());
    return out;
  }

  // One event in its own transaction (pg_events.h); prunes old rows now and then.
  Result<void> write(const std::string& type, const std::string& data) {
    std::lock_guard lock(writer_mutex);
    if (std::chrono::steady_clock::now() - last_prune > 60s) {
      (void)writer_db->exec(prune_sql);
      last_prune = std::chrono::steady_clock::now();
    }
    if (auto b = writer_db->exec("BEGIN"); !b) return std::unexpected(b.error());
    if (auto e = pg_events::insert(*writer_db, type, data); !e) {
      writer_db->rollback();
      return std::unexpected(e.error());
    }
    if (auto c = writer_db->exec("COMMIT"); !c) {
      writer_db->rollback();
      return std::unexpected(c.error());
    }
    return {};
  }

  bool stopped() {
    std::lock_guard lock(mutex);
    return stopping;
  }

  // LISTEN (again after a lost connection), then deliver what is new after each wake or poll.
  void listener_loop() {
    bool listening = false;
    while (!stopped()) {
      if (!listening)
        listening =
            listener_db->exec("LISTEN basso_events") && listener_db->exec("LISTEN basso_commands");
      auto heard =
          listening ? listener_db->notifications(250ms) : Result<std::vector<pg::Notification>>{};
      if (!heard) listening = false;
      if (heard)
        for (const auto& n : *heard)
          if (n.channel == "basso_commands" && n.payload == node && commands) commands();
      deliver_new();
      if (!listening) std::this_thread::sleep_for(250ms);
    }
  }

  void deliver_new() {
    for (;;) {
      auto r = listener_db->exec(
          "SELECT seq, type, data FROM events WHERE seq > $1 ORDER BY seq LIMIT 1000",
          {std::to_string(bus.last_id())});
      if (!r) return;
      for (const Event& e : read_events(*r)) bus.deliver(e);
      if (r->size() < 1000) return;
    }
  }
};

PgEventLog::PgEventLog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PgEventLog::~PgEventLog() { stop(); }

Result<std::unique_ptr<PgEventLog>> PgEventLog::open(const std::string& url,
                                                     const std::string& node, EventBus& bus) {
  auto w = pg::Connection::open(url);
  if (!w) return std::unexpected(w.error());
  auto l = pg::Connection::open(url);
  if (!l) return std::unexpected(l.error());
  auto newest = (*w)->exec("SELECT coalesce(max(seq), 0) FROM events");
  if (!newest) return std::unexpected(newest.error());
  auto impl = std::make_unique<Impl>(std::move(*w), std::move(*l), node, bus);
  bus.start_at(static_cast<std::uint64_t>(newest->int64(0, 0)),
               [i = impl.get()](std::uint64_t after, std::uint64_t before) {
                 return i->replay(after, before);
               });
  return std::unique_ptr<PgEventLog>(new PgEventLog(std::move(impl)));
}

Result<void> PgEventLog::append(const std::string& type, const std::string& data) {
  return impl_->write(type, data);
}

void PgEventLog::start(std::function<void()> commands) {
  impl_->commands = std::move(commands);
  impl_->listener = std::thread([i = impl_.get()] { i->listener_loop(); });
}

void PgEventLog::stop() {
  impl_->bus.start_at(0, {});  // the bus may outlive the log: no more replays from the table
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  if (impl_->listener.joinable()) impl_->listener.join();
}

}  // namespace basso::server
