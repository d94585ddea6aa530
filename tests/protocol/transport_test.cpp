// Serial and TCP ByteStreams on real ptys and loopback sockets.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <thread>

#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/tcp_stream.h"
#include "basso/sim/pty.h"

namespace basso::protocol {
namespace {

using namespace std::chrono_literals;

std::span<const std::byte> bytes_of(std::string_view s) { return std::as_bytes(std::span(s)); }

std::string read_some(ByteStream& s, std::chrono::milliseconds timeout) {
  std::array<std::byte, 256> buffer{};
  auto n = s.read(buffer, timeout);
  EXPECT_TRUE(n) << n.error().to_string();
  return n ? std::string(reinterpret_cast<const char*>(buffer.data()), *n) : "";
}

TEST(TransportSerial, RoundTripOverAPtyAndReadTimeoutIsNotAnError) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty);
  auto port = open_serial_port(pty->slave_path(), {.baud = 115200});
  ASSERT_TRUE(port) << port.error().to_string();
  EXPECT_EQ((*port)->describe(), pty->slave_path() + " @ 115200");
  ASSERT_TRUE((*port)->write(bytes_of("G0X1\n"), 1s));
  char got[16] = {};
  for (int i = 0; i < 100 && ::read(pty->master_fd(), got, sizeof got) <= 0; ++i)
    std::this_thread::sleep_for(5ms);
  EXPECT_STREQ(got, "G0X1\n");
  ASSERT_EQ(::write(pty->master_fd(), "ok\r\n", 4), 4);
  EXPECT_EQ(read_some(**port, 1s), "ok\r\n");
  EXPECT_EQ(read_some(**port, 20ms), "");  // timeout: 0 bytes, not an error
}

TEST(TransportSerial, ExclusiveOpenRefusesASecondSender) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty);
  auto first = open_serial_port(pty->slave_path());
  ASSERT_TRUE(first);
  auto second = open_serial_port(pty->slave_path());
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().code, ErrorCode::conflict);
  (*first)->close();
  EXPECT_FALSE((*first)->is_open());
  ASSERT_TRUE((*first)->reopen());  // reconnect after a close
  EXPECT_TRUE((*first)->is_open());
}

TEST(TransportSerial, HangUpIsConnectionLost) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty);
  auto port = open_serial_port(pty->slave_path());
  ASSERT_TRUE(port);
  pty->close();
  std::array<std::byte, 16> buffer{};
  auto n = (*port)->read(buffer, 1s);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, ErrorCode::connection_lost);
}

TEST(TransportSerial, MissingDeviceAndBadBaud) {
  auto missing = open_serial_port("/dev/does-not-exist-basso");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::file_not_found);
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty);
  EXPECT_EQ(open_serial_port(pty->slave_path(), {.baud = 0}).error().code,
            ErrorCode::invalid_argument);
}

TEST(TransportTcp, LoopbackRoundTripPeerCloseAndRefused) {
  int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  socklen_t len = sizeof addr;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len);
  std::uint16_t port = ntohs(addr.sin_port);

  auto link = connect_tcp({"127.0.0.1", port});
  ASSERT_TRUE(link) << link.error().to_string();
  int peer = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  ASSERT_TRUE((*link)->write(bytes_of("?"), 1s));
  char c = 0;
  ASSERT_EQ(::read(peer, &c, 1), 1);
  EXPECT_EQ(c, '?');
  ASSERT_EQ(::write(peer, "<Idle>\r\n", 8), 8);
  EXPECT_EQ(read_some(**link, 1s), "<Idle>\r\n");
  ::close(peer);
  std::array<std::byte, 16> buffer{};
  auto n = (*link)->read(buffer, 1s);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, ErrorCode::connection_lost);
  ::close(listener);

  auto refused = connect_tcp({"127.0.0.1", port});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::io_error);
}

TEST(TransportTcp, HostPortParsing) {
  auto hp = parse_host_port("localhost:2300");
  ASSERT_TRUE(hp);
  EXPECT_EQ(hp->host, "localhost");
  EXPECT_EQ(hp->port, 2300);
  EXPECT_EQ(parse_host_port("[::1]:23")->host, "::1");
  EXPECT_FALSE(parse_host_port("localhost"));
  EXPECT_FALSE(parse_host_port("host:0"));
  EXPECT_FALSE(parse_host_port("host:70000"));
  EXPECT_FALSE(parse_host_port(":23"));
  EXPECT_EQ(parse_host_port("host:x").error().code, ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace basso::protocol
