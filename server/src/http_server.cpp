#include "basso/server/http_server.h"

#include <sys/resource.h>

#include <thread>

#include <boost/asio.hpp>

#include "http_api.h"
#include "http_session.h"

namespace basso::server {

namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

constexpr int reserved_band = 16;   // connections past the cap still read for GET /api/health
constexpr rlim_t spare_files = 64;  // descriptors kept for the store, machine links, artifacts

// Raises the soft limit on open files to the hard limit, and checks that the connection cap
// and its reserved band fit under it (issue 18 item 2: at 1024 files nobody was answered).
Result<void> raise_file_limit(const Limits& limits) {
  rlimit l{};
  if (getrlimit(RLIMIT_NOFILE, &l) != 0) return {};
  if (l.rlim_cur < l.rlim_max) {
    rlimit raised = l;
    raised.rlim_cur = l.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) l = raised;
  }
  const rlim_t needed = static_cast<rlim_t>(limits.max_connections + reserved_band) + spare_files;
  if (l.rlim_cur != RLIM_INFINITY && l.rlim_cur < needed)
    return fail(ErrorCode::invalid_argument,
                "limits.max_connections = " + std::to_string(limits.max_connections) + " needs " +
                    std::to_string(needed) + " open files; the process may open only " +
                    std::to_string(l.rlim_cur) + " (ulimit -n)");
  return {};
}

}  // namespace

struct HttpServer::Impl {
  Impl(JobManager& jobs_, EventBus& events_, Metrics& metrics_)
      : api(jobs_, events_, metrics_), jobs(jobs_), events(events_) {}

  void accept() {
    acceptor.async_accept(net::make_strand(ioc),
                          [this](boost::system::error_code ec, tcp::socket socket) {
                            if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
                            if (!ec) {
                              socket.set_option(tcp::no_delay(true), ec);
                              const int open = api.metrics().connections.load();
                              const int cap = jobs.config().limits.max_connections;
                              if (open >= cap + reserved_band) {
                                ++api.metrics().refused_connections;
                                refuse_connection(socket);
                              } else {
                                start_session(std::move(socket), context, open >= cap);
                              }
                            }
                            accept();
                          });
  }

  Api api;
  JobManager& jobs;
  EventBus& events;
  SseHub hub;
  // Parses and checks uploads off the I/O threads; joined in stop() before the io_context goes.
  net::thread_pool handlers{2};
  SessionContext context{api, hub, jobs.config().limits, handlers};
  // Declared after what sessions use: destroying the io_context destroys the sessions its
  // abandoned handlers still hold, and they must find api and hub alive.
  net::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::uint64_t subscription = 0;
  std::vector<std::thread> threads;
  int port = 0;
  bool running = false;
};

HttpServer::HttpServer(JobManager& jobs, EventBus& events, Metrics& metrics)
    : impl_(std::make_unique<Impl>(jobs, events, metrics)) {}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->port; }

Result<void> HttpServer::start() {
  auto& d = *impl_;
  const DaemonConfig& c = d.jobs.config();
  if (auto ok = raise_file_limit(c.limits); !ok) return ok;
  boost::system::error_code ec;
  auto address = net::ip::make_address(c.listen_host, ec);
  if (ec) return fail(ErrorCode::invalid_argument, "bad listen address " + c.listen_host);
  tcp::endpoint endpoint(address, static_cast<unsigned short>(c.listen_port));
  d.acceptor.open(endpoint.protocol(), ec);
  if (!ec) d.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) d.acceptor.bind(endpoint, ec);
  if (!ec) d.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    return fail(ErrorCode::io_error, "cannot listen on " + c.listen_host + ":" +
                                         std::to_string(c.listen_port) + ": " + ec.message());
  d.port = d.acceptor.local_endpoint().port();
  d.subscription = d.events.subscribe([&hub = d.hub](const Event& e) { hub.publish(e); });
  d.accept();
  d.running = true;
  for (int i = 0; i < c.io_threads; ++i) d.threads.emplace_back([&d] { d.ioc.run(); });
  return {};
}

void HttpServer::stop() {
  auto& d = *impl_;
  if (!d.running) return;
  d.running = false;
  d.events.unsubscribe(d.subscription);
  net::post(d.ioc, [&d] {
    boost::system::error_code ec;
    d.acceptor.close(ec);
  });
  d.ioc.stop();
  d.handlers.join();  // a request still being checked finishes; its answer is abandoned
  for (auto& t : d.threads) t.join();
  d.threads.clear();
  d.hub.clear();  // the sinks hold executors of the io_context
}

}  // namespace basso::server
