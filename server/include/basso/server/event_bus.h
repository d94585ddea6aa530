#pragma once
// Publish/subscribe for Server-Sent Events: job state changes, progress (throttled by the
// publisher) and machine status. Subscribers are called on the publishing thread and must only
// queue the event (the SSE session posts it to its socket's strand).
//
// Numbering: every event has an increasing id, the SSE `id:` field. One node (SQLite) numbers
// its own events (publish); several nodes (PostgreSQL, docs/scale-out.md) number them in the
// shared `events` table and the node's event log hands them over in order (deliver). The bus
// keeps the last `ring_size` events, and an older gap is read from the replay source (the shared
// table), so a client reconnecting with Last-Event-ID gets what it missed, once (subscribe_after).

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace basso::server {

struct Event {
  std::uint64_t id = 0;  // increasing; the SSE "id:" field
  std::string type;      // "job", "progress", "machine"
  std::string data;      // JSON object text
};

class EventBus {
 public:
  using Subscriber = std::function<void(const Event&)>;
  // Stored events with after < id < before, oldest first (the shared table).
  using ReplaySource = std::function<std::vector<Event>(std::uint64_t after, std::uint64_t before)>;
  static constexpr std::size_t ring_size = 4096;    // events kept in memory for replays
  static constexpr std::size_t max_replay = 10000;  // a longer gap replays its newest part

  std::uint64_t subscribe(Subscriber s) {
    std::lock_guard lock(mutex_);
    subscribers_[++next_sub_] = std::move(s);
    return next_sub_;
  }
  // Atomically: the events after `after` (none when nullopt) are handed to `replay` as one batch,
  // then `attach` runs, both under the bus lock, so that no event is lost or seen twice between
  // the replay and whatever `attach` subscribes.
  void subscribe_after(std::optional<std::uint64_t> after,
                       const std::function<void(const std::vector<Event>&)>& replay,
                       const std::function<void()>& attach) {
    std::lock_guard lock(mutex_);
    std::vector<Event> missed;
    if (after && *after < last_id_) {
      const std::uint64_t before = ring_.empty() ? last_id_ + 1 : ring_.front().id;
      if (source_ && *after + 1 < before) missed = source_(*after, before);
      for (const Event& e : ring_)
        if (e.id > *after) missed.push_back(e);
      if (missed.size() > max_replay)
        missed.erase(missed.begin(), missed.end() - static_cast<std::ptrdiff_t>(max_replay));
    }
    replay(missed);
    attach();
  }
  void unsubscribe(std::uint64_t token) {
    std::lock_guard lock(mutex_);
    subscribers_.erase(token);
  }
  // One node: the bus numbers the event.
  void publish(std::string type, std::string data) {
    std::lock_guard lock(mutex_);
    dispatch(Event{last_id_ + 1, std::move(type), std::move(data)});
  }
  // Several nodes: an event numbered by the shared table; ids must increase (older ones are
  // dropped as already seen).
  void deliver(const Event& e) {
    std::lock_guard lock(mutex_);
    if (e.id > last_id_) dispatch(e);
  }
  // Several nodes: where this node's view of the shared table starts (its newest id at start),
  // and where older events are read from.
  void start_at(std::uint64_t last_id, ReplaySource source) {
    std::lock_guard lock(mutex_);
    last_id_ = std::max(last_id_, last_id);
    source_ = std::move(source);
  }
  std::uint64_t last_id() const {
    std::lock_guard lock(mutex_);
    return last_id_;
  }
  std::size_t subscriber_count() const {
    std::lock_guard lock(mutex_);
    return subscribers_.size();
  }

 private:
  void dispatch(const Event& e) {  // under mutex_
    last_id_ = e.id;
    ring_.push_back(e);
    if (ring_.size() > ring_size) ring_.pop_front();
    for (auto& [token, s] : subscribers_) s(e);
  }

  mutable std::mutex mutex_;
  std::map<std::uint64_t, Subscriber> subscribers_;
  std::deque<Event> ring_;
  ReplaySource source_;
  std::uint64_t next_sub_ = 0;
  std::uint64_t last_id_ = 0;
};

}  // namespace basso::server
