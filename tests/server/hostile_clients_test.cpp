// Issue 18 item 2 over real loopback sockets: a connection cap with a reserved slot for
// GET /api/health, a cap on event streams, event streams whose reader stops reading are closed,
// and the file limit raised at start. Waits are bounded loops on the daemon's own gauges.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

// A client socket on loopback; closed when it goes.
class RawClient {
 public:
  explicit RawClient(int port, int receive_buffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0)
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    timeval tv{10, 0};  // a read that hangs fails the test instead of hanging it
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;
  bool connected() const { return connected_; }
  void send(const std::string& bytes) {
    EXPECT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  // Reads until `marker` arrived, the peer closed, or the read timed out.
  std::string read_until(const std::string& marker) {
    std::string got;
    char buf[4096];
    while (got.find(marker) == std::string::npos) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<std::size_t>(n));
    }
    return got;
  }
  std::string read_all() { return read_until("\x01never"); }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

// Waits (bounded: 20 s) until `done()` holds; whether it did.
template <class F>
bool eventually(F done) {
  for (int i = 0; i < 2000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

nlohmann::json body_json(const std::string& raw) {
  auto at = raw.find("\r\n\r\n");
  return at == std::string::npos ? nlohmann::json()
                                 : nlohmann::json::parse(raw.substr(at + 4), nullptr, false);
}

class HostileClients : public DaemonFixture {
 protected:
  int open_connections() { return daemon->metrics().connections.load(); }
  int open_streams() { return daemon->metrics().sse_clients.load(); }
};

TEST_F(HostileClients, IdleConnectionsPastTheCapLeaveHealthAnsweredAndGet503) {
  start(R"("limits": {"max_connections": 6, "max_sse_clients": 2})");
  // Slowloris below the cap: legitimate requests are still answered.
  std::vector<std::unique_ptr<RawClient>> idle;
  for (int i = 0; i < 4; ++i) idle.push_back(std::make_unique<RawClient>(daemon->port()));
  idle.back()->send("GET /api/health HTTP/1.1\r\nHost: x\r\nX-Slow: ");  // a header never finished
  ASSERT_TRUE(eventually([&] { return open_connections() == 4; }));
  EXPECT_EQ(call("GET", "/api/jobs").status, 200);  // its kept-alive connection is the fifth
  // Past the cap: GET /api/health is answered, anything else gets a clear 503 and a close.
  const int before = open_connections();
  for (int i = 0; i < 3; ++i) idle.push_back(std::make_unique<RawClient>(daemon->port()));
  ASSERT_TRUE(eventually([&] { return open_connections() == before + 3; }));
  ASSERT_GE(open_connections(), 6);
  RawClient health(daemon->port());
  health.send("GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n");
  const std::string h = health.read_all();  // the server closes after answering
  EXPECT_EQ(h.rfind("HTTP/1.1 200", 0), 0u) << h.substr(0, 200);
  EXPECT_EQ(body_json(h)["status"], "ok");
  RawClient jobs(daemon->port());
  jobs.send("GET /api/jobs HTTP/1.1\r\nHost: x\r\n\r\n");
  const std::string j = jobs.read_all();
  EXPECT_EQ(j.rfind("HTTP/1.1 503", 0), 0u) << j.substr(0, 200);
  EXPECT_NE(j.find("Connection: close"), std::string::npos);
  EXPECT_EQ(body_json(j)["error"]["code"], "too_large");
  EXPECT_NE(body_json(j)["error"]["message"].get<std::string>().find("limits.max_connections"),
            std::string::npos);
  EXPECT_GE(daemon->metrics().refused_connections.load(), 1u);
  // The idle ones go: everything is answered again, nothing was lost.
  idle.clear();
  ASSERT_TRUE(eventually([&] { return open_connections() <= 1; }));  // the fixture's client
  EXPECT_EQ(call("GET", "/api/jobs").status, 200);
}

TEST_F(HostileClients, EventStreamsPastTheirCapGet503AndTheRestIsServed) {
  start(R"("limits": {"max_connections": 32, "max_sse_clients": 2})");
  const std::string ask = "GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n";
  RawClient a(daemon->port()), b(daemon->port());
  a.send(ask);
  b.send(ask);
  EXPECT_NE(a.read_until("bassod events").find("text/event-stream"), std::string::npos);
  EXPECT_NE(b.read_until("bassod events").find("text/event-stream"), std::string::npos);
  RawClient c(daemon->port());
  c.send(ask);
  const std::string refused = c.read_all();
  EXPECT_EQ(refused.rfind("HTTP/1.1 503", 0), 0u) << refused.substr(0, 200);
  EXPECT_NE(
      body_json(refused)["error"]["message"].get<std::string>().find("limits.max_sse_clients"),
      std::string::npos);
  EXPECT_EQ(call("GET", "/api/health").status, 200);
  EXPECT_EQ(call("GET", "/api/jobs").status, 200);
  EXPECT_EQ(open_streams(), 2);
}

TEST_F(HostileClients, AnEventStreamWhoseReaderStopsReadingIsClosed) {
  start(R"("limits": {"sse_write_timeout_s": 0.5})");
  RawClient reader(daemon->port(), 4096);  // a small window: the server's writes stall soon
  reader.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  ASSERT_NE(reader.read_until("bassod events").find("text/event-stream"), std::string::npos);
  ASSERT_EQ(open_streams(), 1);
  // 300 events of 32 KB (fewer than the 1000 frames a stream may queue): the socket buffers
  // fill, a write waits past the timeout, and the server closes the stream.
  const std::string data = "{\"pad\": \"" + std::string(32 * 1024, 'x') + "\"}";
  for (int i = 0; i < 300; ++i) daemon->events().publish("machine", data);
  EXPECT_TRUE(eventually([&] { return open_streams() == 0; }));
  EXPECT_EQ(call("GET", "/api/health").status, 200);
}

TEST_F(HostileClients, TheFileLimitIsRaisedToTheHardLimitAtStart) {
  start();
  rlimit l{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &l), 0);
  EXPECT_EQ(l.rlim_cur, l.rlim_max);
}

TEST(HostileClientsConfig, ConnectionLimitsAreValidated) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "machines");
  for (const char* bad :
       {R"({"max_connections": 0})", R"({"max_connections": 100000})",
        R"({"max_connections": 10, "max_sse_clients": 11})", R"({"max_sse_clients": 0})",
        R"({"sse_write_timeout_s": 0})", R"({"max_data_bytes": -1})"}) {
    const std::string text =
        std::string(R"({"data_dir": "data", "machines_dir": "machines", "limits": )") + bad + "}";
    auto c = parse_config(text, dir.path(), "bassod.json");
    ASSERT_FALSE(c) << bad;
    EXPECT_NE(c.error().to_string().find("limits."), std::string::npos) << c.error().to_string();
  }
}

}  // namespace
}  // namespace basso::server
