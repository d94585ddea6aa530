// One HTTP connection (http_session.h): the Beast session of bassod.
#include "http_session.h"

#include <array>
#include <charconv>
#include <chrono>
#include <deque>
#include <limits>
#include <memory>
#include <optional>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "basso/base/version.h"
#include "http_api.h"
#include "http_request.h"

namespace basso::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

namespace {

std::string over_cap_message(const Limits& limits) {
  return "the server is at its limit of " + std::to_string(limits.max_connections) +
         " connections (limits.max_connections); retry later";
}

// The Last-Event-ID header as an event id; nullopt when absent or not a number (a fresh stream).
std::optional<std::uint64_t> last_event_id(const std::string& header) {
  std::uint64_t id = 0;
  auto [p, ec] = std::from_chars(header.data(), header.data() + header.size(), id);
  if (header.empty() || ec != std::errc{} || p != header.data() + header.size())
    return std::nullopt;
  return id;
}

std::string sse_frame(const Event& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, SessionContext& context, bool over_cap)
      : stream_(std::move(socket)),
        api_(context.api),
        hub_(context.hub),
        limits_(context.limits),
        handlers_(context.handlers),
        over_cap_(over_cap) {
    ++api_.metrics().connections;
  }
  ~Session() {
    if (sse_) --api_.metrics().sse_clients;
    --api_.metrics().connections;
  }
  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_header(); });
  }

 private:
  void read_header() {
    parser_ = std::make_unique<http::request_parser<http::string_body>>();
    prepare_parser(*parser_);
    // Idle keep-alive connections are closed after a minute; one past the connection cap gets
    // five seconds to say what it wants.
    stream_.expires_after(over_cap_ ? 5s : 60s);
    http::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    if (ec) return refuse_or_close(ec);
    auto& h = parser_->get();
    request_ = request_of(h);
    if (over_cap_) return answer_over_cap();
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
    if (heavy_request(request_)) return handle_off_io();
    respond(api_.handle(request_));
  }

  void respond(ApiResponse r) {
    if (r.event_stream) return start_event_stream();
    send(std::move(r), keep_alive_);
  }

  // Parses and checks the upload on the handler pool; the answer is written back on this
  // session's strand. Nothing else touches the session meanwhile (no operation is pending).
  void handle_off_io() {
    ++api_.metrics().uploads_in_progress;
    net::post(handlers_, [self = shared_from_this()] {
      ApiResponse r = self->api_.handle(self->request_);
      --self->api_.metrics().uploads_in_progress;
      auto executor = self->stream_.get_executor();
      net::post(executor, [self, r = std::move(r)]() mutable { self->respond(std::move(r)); });
    });
  }

  // Past limits.max_connections: GET /api/health is answered (the reserved slot), anything else
  // gets 503 with a JSON error; the connection closes either way.
  void answer_over_cap() {
    version_ = parser_->get().version();
    const std::string path = request_.target.substr(0, request_.target.find('?'));
    ApiResponse r;
    if (request_.method == "GET" && path == "/api/health" &&
        !api_.precheck(request_, std::nullopt)) {
      r = api_.handle(request_);
    } else {
      ++api_.metrics().refused_connections;
      r = Api::error(Error{ErrorCode::too_large, over_cap_message(limits_)}, 503);
      r.headers.emplace_back("Retry-After", "1");
      api_.metrics().count_request(503);
    }
    r.close = true;
    send(std::move(r), false);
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
    Response& message = *res;  // kept alive by the handler's copy of `res`
    http::async_write(stream_, message,
                      [self = shared_from_this(), res = std::move(res), keep_alive](
                          beast::error_code ec, std::size_t) {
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
    if (++api_.metrics().sse_clients > limits_.max_sse_clients) {
      --api_.metrics().sse_clients;
      auto r = Api::error(
          Error{ErrorCode::too_large, "the server has its limit of " +
                                          std::to_string(limits_.max_sse_clients) +
                                          " event streams open (limits.max_sse_clients)"},
          503);
      r.close = true;
      r.headers.emplace_back("Retry-After", "2");
      api_.metrics().count_request(503);
      return send(std::move(r), false);
    }
    sse_ = true;
    api_.metrics().count_request(200);
    stream_.expires_never();
    // A reconnect gets what it missed after Last-Event-ID first, as one frame, then the live
    // events: both under the bus lock (EventBus::subscribe_after), so none twice, none lost. The
    // stream is subscribed before its header goes out: nothing published after it is missed.
    std::weak_ptr<Session> weak = shared_from_this();
    auto executor = stream_.get_executor();
    std::string missed_frames;
    api_.events().subscribe_after(
        last_event_id(request_.last_event_id),
        [&](const std::vector<Event>& missed) {
          for (const Event& e : missed) missed_frames += sse_frame(e);
        },
        [&] {
          hub_.add(weak, [weak, executor](const Event& e) {
            if (auto self = weak.lock())
              net::post(executor, [self, frame = sse_frame(e)]() mutable {
                self->queue_frame(std::move(frame));
              });
          });
        });
    queue_frame(
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n"
        "Connection: close\r\nX-Accel-Buffering: no\r\n\r\n: bassod events\nretry: 2000\n\n");
    if (!missed_frames.empty()) queue_frame(std::move(missed_frames));
    watch_peer();
    heartbeat();
  }
  void queue_frame(std::string frame) {
    if (closed_) return;
    if (outbox_.size() > 1000) return close_stream();  // a reader that never reads is dropped
    outbox_.push_back(std::move(frame));
    if (outbox_.size() == 1) write_frame();
  }
  // Every frame must be taken by the reader within limits.sse_write_timeout_s (the stream's
  // timer closes the socket otherwise); the peer watch reads the raw socket, without a timeout.
  void write_frame() {
    stream_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(limits_.sse_write_timeout_s)));
    net::async_write(stream_, net::buffer(outbox_.front()),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->close_stream();
                       self->stream_.expires_never();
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
  // A fresh parser per request (a Beast parser reads one message); set from the first read_header.
  std::unique_ptr<http::request_parser<http::string_body>> parser_;
  ApiRequest request_;
  bool keep_alive_ = true;
  unsigned version_ = 11;
  Api& api_;
  SseHub& hub_;
  const Limits& limits_;
  net::thread_pool& handlers_;
  bool over_cap_ = false;
  std::shared_ptr<std::array<char, 16384>> drain_;
  std::shared_ptr<net::steady_timer> timer_;
  std::deque<std::string> outbox_;
  bool sse_ = false, closed_ = false;
};

}  // namespace

void start_session(tcp::socket socket, SessionContext& context, bool over_cap) {
  std::make_shared<Session>(std::move(socket), context, over_cap)->run();
}

void refuse_connection(tcp::socket& socket) {
  const std::string body = Api::error(Error{ErrorCode::too_large,
                                            "the server is over its connection limit "
                                            "(limits.max_connections); retry later"})
                               .body;
  const std::string answer =
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
      "Connection: close\r\nRetry-After: 1\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  beast::error_code ec;
  socket.non_blocking(true, ec);
  socket.send(net::buffer(answer), 0, ec);  // a fresh socket's send buffer takes it whole
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
}

}  // namespace basso::server
