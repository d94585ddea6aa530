#pragma once
// The HTTP server (Boost.Beast over Asio): accepts connections on the configured address, parses
// requests with the configured limits and hands them to the API (docs/api.md). Keep-alive,
// `Expect: 100-continue`, early 413/415/401 before a body is read, Server-Sent Events on
// GET /api/events. Limits (config.h, Limits): max_connections with a reserved band for
// GET /api/health, max_sse_clients, sse_write_timeout_s; uploads are parsed and checked on a
// small handler pool, off the I/O threads. Beast stays inside http_server.cpp/http_session.cpp.

#include <memory>
#include <string_view>

#include "basso/base/error.h"
#include "basso/server/event_bus.h"
#include "basso/server/job_manager.h"
#include "basso/server/metrics.h"

namespace basso::server {

class HttpServer {
 public:
  HttpServer(JobManager& jobs, EventBus& events, Metrics& metrics);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds config().listen_host:listen_port (0 = ephemeral) and starts config().io_threads.
  Result<void> start();
  int port() const;  // the bound port (after start)
  // Stops accepting, closes every connection (event streams included), joins the threads.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Constant-time comparison for the API token: the time taken does not depend on where the
// inputs differ (a wrong token must not leak its matching prefix).
bool constant_time_equal(std::string_view a, std::string_view b);

}  // namespace basso::server
