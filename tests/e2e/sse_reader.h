#pragma once
// A raw Server-Sent Events client for the end-to-end tests: GET /api/events on a loopback
// socket, optionally with Last-Event-ID, parsing `id:` / `event:` / `data:` frames. Reads poll
// with a deadline (no sleeps); the stream ends when the object goes (the client closes).

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace basso::e2e {

struct SseEvent {
  std::uint64_t id = 0;
  std::string type, data;
};

class SseReader {
 public:
  // Connects and sends the request; ok() says whether the server answered 200 within 10 s.
  explicit SseReader(int port, std::optional<std::uint64_t> last_event_id = std::nullopt)
      : SseReader(port, last_event_id ? std::to_string(*last_event_id) : std::string()) {}
  // `last_event_id`: the Last-Event-ID header's text as sent ("" = none).
  SseReader(int port, const std::string& last_event_id) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    std::string req =
        "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n";
    if (!last_event_id.empty()) req += "Last-Event-ID: " + last_event_id + "\r\n";
    req += "\r\n";
    if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size()))
      return;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (buffer_.find("\r\n\r\n") == std::string::npos && fill(deadline)) {
    }
    const auto end = buffer_.find("\r\n\r\n");
    if (end == std::string::npos) return;
    ok_ = buffer_.rfind("HTTP/1.1 200", 0) == 0;
    buffer_.erase(0, end + 4);
  }
  ~SseReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  SseReader(const SseReader&) = delete;
  SseReader& operator=(const SseReader&) = delete;

  bool ok() const { return ok_; }
  // Events read until `done(all so far)` says true or `timeout` passes; false on the timeout or
  // when the stream ended.
  bool read_until(const std::function<bool(const std::vector<SseEvent>&)>& done,
                  std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      parse();
      if (done(events_)) return true;
      if (!fill(deadline)) return false;
    }
  }
  const std::vector<SseEvent>& events() const { return events_; }

 private:
  bool fill(std::chrono::steady_clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  void parse() {  // whole frames only; comments (": keep-alive") and `retry:` are skipped
    for (auto end = buffer_.find("\n\n"); end != std::string::npos; end = buffer_.find("\n\n")) {
      const std::string frame = buffer_.substr(0, end);
      buffer_.erase(0, end + 2);
      SseEvent e;
      bool any = false;
      std::size_t start = 0;
      while (start <= frame.size()) {
        auto nl = frame.find('\n', start);
        if (nl == std::string::npos) nl = frame.size();
        const std::string line = frame.substr(start, nl - start);
        if (line.rfind("id: ", 0) == 0) e.id = std::stoull(line.substr(4));
        if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
        if (line.rfind("data: ", 0) == 0) {
          e.data = line.substr(6);
          any = true;
        }
        start = nl + 1;
      }
      if (any) events_.push_back(std::move(e));
    }
  }

  int fd_ = -1;
  bool ok_ = false;
  std::string buffer_;
  std::vector<SseEvent> events_;
};

}  // namespace basso::e2e
