#pragma once
// One HTTP connection of bassod (Boost.Beast): reads requests with the configured limits, hands
// them to the Api, writes the answers, and switches to Server-Sent Events for GET /api/events.
// Private to server/src; Beast stays in the .cpp files.

#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>

#include "basso/server/config.h"
#include "basso/server/event_bus.h"

namespace basso::server {

class Api;

// Fans events out to the open event streams. Sessions are held weakly and pruned lazily, so a
// session's destruction never has to take the hub's lock.
class SseHub {
 public:
  using Sink = std::function<void(const Event&)>;
  void add(std::weak_ptr<void> owner, Sink sink) {
    std::lock_guard lock(mutex_);
    sinks_.emplace_back(std::move(owner), std::move(sink));
  }
  void clear() {
    std::lock_guard lock(mutex_);
    sinks_.clear();
  }
  void publish(const Event& e) {
    std::vector<Sink> live;
    {
      std::lock_guard lock(mutex_);
      for (auto it = sinks_.begin(); it != sinks_.end();) {
        if (it->first.expired())
          it = sinks_.erase(it);
        else
          live.push_back((it++)->second);
      }
    }
    for (auto& s : live) s(e);
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<std::weak_ptr<void>, Sink>> sinks_;
};

// What every session of one server shares. `handlers` runs the requests that parse and check
// uploads (POST /api/jobs, POST /api/uploads), so the I/O threads stay free for the rest.
struct SessionContext {
  Api& api;
  SseHub& hub;
  const Limits& limits;
  boost::asio::thread_pool& handlers;
};

// Starts serving `socket` (accepted on a strand). `over_cap`: the connection is past
// limits.max_connections; it is read for its header only, GET /api/health is answered and
// anything else gets 503 (then the connection closes).
void start_session(boost::asio::ip::tcp::socket socket, SessionContext& context, bool over_cap);

// For a connection past even the reserved band: a 503 JSON answer written without reading the
// request (never blocking: the socket is fresh), then closed.
void refuse_connection(boost::asio::ip::tcp::socket& socket);

}  // namespace basso::server
