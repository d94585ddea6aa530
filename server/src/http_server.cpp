#include "basso/server/http_server.h"

#include "basso/base/version.h"

#include <chrono>
#include <deque>
#include <limits>
#include <list>
#include <optional>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "http_api.h"

namespace basso::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

namespace {

// Fans events out to the open event streams. Sessions are held weakly and pruned lazily, so a
// session's destruction never has to take the hub's lock.
class SseHub {
 public:
  using Sink = std::function<void(const Event&)>;
  void add(std::weak_ptr<void> owner, Sink sink) {
    std::lock_guard lock(mutex_);
    sinks_.push_back({std::move(owner), std::move(sink)});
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

std::string sse_frame(const Event& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
}

// The answer to a request that does not parse, or nullopt when `ec` is no parse error.
std::optional<ApiResponse> malformed_request(beast::error_code ec) {
  if (ec.category() != beast::http::make_error_code(http::error::bad_method).category())
    return std::nullopt;
  int status = 400;
  ErrorCode code = ErrorCode::parse_error;
  std::string what;
  switch (static_cast<http::error>(ec.value())) {
    case http::error::header_limit:
      status = 431;
      code = ErrorCode::too_large;
      what = "request header over the limit of 16384 bytes";
      break;
    case http::error::bad_content_length:
      what = "bad Content-Length header";
      break;
    case http::error::bad_transfer_encoding:
      what = "bad Transfer-Encoding header";
      break;
    case http::error::bad_chunk:
    case http::error::bad_chunk_extension:
      what = "bad chunk size line in a chunked body";
      break;
    case http::error::bad_line_ending:
    case http::error::bad_method:
    case http::error::bad_target:
    case http::error::bad_version:
    case http::error::bad_field:
    case http::error::bad_value:
    case http::error::bad_obs_fold:
      what = "malformed request header";
      break;
    default:
      return std::nullopt;  // end_of_stream, partial_message: the client went away
  }
  auto r = Api::error(Error{code, what + " (" + ec.message() + ")"}, status);
  r.close = true;
  return r;
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Api& api, SseHub& hub)
      : stream_(std::move(socket)), api_(api), hub_(hub) {}
  ~Session() {
    if (sse_) --api_.metrics().sse_clients;
  }
  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_header(); });
  }

 private:
  void read_header() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    // No body limit while reading the header: Beast would refuse a large Content-Length before
    // precheck() could answer it with a JSON 413. The real limit is set after the header.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    stream_.expires_after(60s);  // idle keep-alive connections are closed after a minute
    http::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  ApiRequest request_of(const http::request<http::string_body>& h) const {
    ApiRequest r;
    r.method = std::string(h.method_string());
    r.target = std::string(h.target());
    r.content_type = std::string(h[http::field::content_type]);
    r.authorization = std::string(h[http::field::authorization]);
    r.if_none_match = std::string(h[http::field::if_none_match]);
    r.cookie = std::string(h[http::field::cookie]);
    r.origin = std::string(h[http::field::origin]);
    r.sec_fetch_site = std::string(h["Sec-Fetch-Site"]);
    r.host = std::string(h[http::field::host]);
    return r;
  }

  void on_header(beast::error_code ec) {
    if (ec) return refuse_or_close(ec);
    auto& h = parser_->get();
    request_ = request_of(h);
    std::optional<std::uint64_t> length;
    if (auto l = parser_->content_length()) length = *l;
    if (auto refused = api_.precheck(request_, length)) {
      api_.metrics().count_request(refused->status);
      return send(std::move(*refused), false);
    }
    parser_->body_limit(api_.body_limit(request_.method, request_.target));
    stream_.expires_after(120s);  // a slow upload gets two minutes
    if (beast::iequals(h[http::field::expect], "100-continue")) {
      auto cont =
          std::make_shared<http::response<http::empty_body>>(http::status::continue_, h.version());
      http::async_write(stream_, *cont,
                        [self = shared_from_this(), cont](beast::error_code e, std::size_t) {
                          if (e) return self->close_quietly(e);
                          self->read_body();
                        });
      return;
    }
    read_body();
  }

  void read_body() {
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_body(ec); });
  }

  void on_body(beast::error_code ec) {
    if (ec == http::error::body_limit) {
      auto r =
          Api::error(Error{ErrorCode::too_large,
                           "request body over the limit of " +
                               std::to_string(api_.body_limit(request_.method, request_.target)) +
                               " bytes (limits.max_upload_bytes)"});
      r.close = true;
      api_.metrics().count_request(413);
      return send(std::move(r), false);
    }
    if (ec) return refuse_or_close(ec);
    request_.body = std::move(parser_->get().body());
    keep_alive_ = parser_->get().keep_alive();
    version_ = parser_->get().version();
    ApiResponse r = api_.handle(request_);
    if (r.event_stream) return start_event_stream();
    send(std::move(r), keep_alive_);
  }

  // A request Beast cannot parse gets a status and a JSON error (docs/api.md, Errors), then the
  // connection closes; a client that went away (EOF, reset, timeout) gets nothing.
  void refuse_or_close(beast::error_code ec) {
    auto refusal = malformed_request(ec);
    if (!refusal) return close_quietly(ec);  // the client went away mid-request: nobody to answer
    api_.metrics().count_request(refusal->status);
    send(std::move(*refusal), false);
  }

  template <class Body>
  void finish(http::response<Body>& res, const ApiResponse& r, bool keep_alive) {
    res.version(version_ ? version_ : 11);
    res.set(http::field::server, "bassod/" + std::string(version));
    if (!r.content_type.empty()) res.set(http::field::content_type, r.content_type);
    for (const auto& [k, v] : r.headers) res.set(k, v);
    res.keep_alive(keep_alive);
    res.prepare_payload();
  }

  void send(ApiResponse r, bool keep_alive) {
    if (r.close) keep_alive = false;
    if (!version_) version_ = parser_ ? parser_->get().version() : 11;
    if (!r.file.empty()) {
      http::file_body::value_type body;
      beast::error_code ec;
      body.open(r.file.c_str(), beast::file_mode::scan, ec);
      if (!ec) {
        auto res = std::make_shared<http::response<http::file_body>>(
            static_cast<http::status>(r.status), version_);
        res->body() = std::move(body);
        finish(*res, r, keep_alive);
        return write(res, keep_alive);
      }
      r = Api::error(Error{ErrorCode::not_found, "artifact vanished"});
    }
    auto res = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(r.status), version_);
    res->body() = std::move(r.body);
    finish(*res, r, keep_alive);
    write(res, keep_alive);
  }

  template <class Response>
  void write(std::shared_ptr<Response> res, bool keep_alive) {
    http::async_write(
        stream_, *res,
        [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
          if (ec) return self->close_quietly(ec);
          if (keep_alive) return self->read_header();
          self->linger_close();
        });
  }

  // After an early refusal the client may still be sending its body: stop sending, drain what
  // arrives for a moment so the peer reads our answer instead of a reset, then close.
  void linger_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(2s);
    drain_ = std::make_shared<std::array<char, 16384>>();
    drain();
  }
  void drain() {
    stream_.async_read_some(net::buffer(*drain_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              if (ec) return self->close_quietly(ec);
                              self->drain();
                            });
  }

  void close_quietly(beast::error_code) {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.socket().close(ec);
  }

  // --- Server-Sent Events -----------------------------------------------------------------
  void start_event_stream() {
    sse_ = true;
    ++api_.metrics().sse_clients;
    api_.metrics().count_request(200);
    stream_.expires_never();
    std::weak_ptr<Session> weak = shared_from_this();
    auto executor = stream_.get_executor();
    hub_.add(weak, [weak, executor](const Event& e) {
      if (auto self = weak.lock())
        net::post(executor,
                  [self, frame = sse_frame(e)]() mutable { self->queue_frame(std::move(frame)); });
    });
    queue_frame(
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n"
        "Connection: close\r\nX-Accel-Buffering: no\r\n\r\n: bassod events\nretry: 2000\n\n");
    watch_peer();
    heartbeat();
  }
  void queue_frame(std::string frame) {
    if (closed_) return;
    if (outbox_.size() > 1000) return close_stream();  // a reader that never reads is dropped
    outbox_.push_back(std::move(frame));
    if (outbox_.size() == 1) write_frame();
  }
  void write_frame() {
    net::async_write(stream_.socket(), net::buffer(outbox_.front()),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->close_stream();
                       self->outbox_.pop_front();
                       if (!self->outbox_.empty()) self->write_frame();
                     });
  }
  void watch_peer() {  // the client closing its end is how an event stream ends
    drain_ = std::make_shared<std::array<char, 16384>>();
    stream_.socket().async_read_some(
        net::buffer(*drain_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
          if (ec) return self->close_stream();
          self->watch_peer();
        });
  }
  void heartbeat() {
    timer_ = std::make_shared<net::steady_timer>(stream_.get_executor(), 15s);
    timer_->async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec || self->closed_) return;
      self->queue_frame(": keep-alive\n\n");
      self->heartbeat();
    });
  }
  void close_stream() {
    if (closed_) return;
    closed_ = true;
    if (timer_) timer_->cancel();
    close_quietly({});
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  ApiRequest request_;
  bool keep_alive_ = true;
  unsigned version_ = 11;
  Api& api_;
  SseHub& hub_;
  std::shared_ptr<std::array<char, 16384>> drain_;
  std::shared_ptr<net::steady_timer> timer_;
  std::deque<std::string> outbox_;
  bool sse_ = false, closed_ = false;
};

}  // namespace

struct HttpServer::Impl {
  Impl(JobManager& jobs_, EventBus& events_, Metrics& metrics_)
      : api(jobs_, events_, metrics_), jobs(jobs_), events(events_) {}

  void accept() {
    acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
      if (!ec) {
        socket.set_option(tcp::no_delay(true), ec);
        std::make_shared<Session>(std::move(socket), api, hub)->run();
      }
      accept();
    });
  }

  Api api;
  JobManager& jobs;
  EventBus& events;
  SseHub hub;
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
  beast::error_code ec;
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
    beast::error_code ec;
    d.acceptor.close(ec);
  });
  d.ioc.stop();
  for (auto& t : d.threads) t.join();
  d.threads.clear();
  d.hub.clear();  // the sinks hold executors of the io_context
}

}  // namespace basso::server
