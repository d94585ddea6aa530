// Issue 18 item 6: `basso sim grbl --tcp` died of SIGPIPE (exit 141) when its client hung up
// after an alarm, garble or reset fault — the simulator wrote its replies to the closed socket.
// The client here sends a line and a burst of status queries, then resets the connection
// without reading; the simulator (in this process, SIGPIPE at its default action) must survive
// every round and answer the next client.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include "basso/sim/grbl_simulator.h"

namespace basso::sim {
namespace {

int connect_to(std::uint16_t port) {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  ::inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

std::uint16_t port_of(const GrblSimulator& sim) {
  const std::string e = sim.endpoint();
  return static_cast<std::uint16_t>(std::stoi(e.substr(e.rfind(':') + 1)));
}

// Until the simulator has accepted its n-th client.
void wait_for(const GrblSimulator& sim, int n) {
  for (int i = 0; i < 500 && sim.stats().connections < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

void wait_disconnected(const GrblSimulator& sim) {
  for (int i = 0; i < 500 && sim.stats().client_connected; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

TEST(SimGrblTcp, ClientHangingUpAfterAFaultDoesNotKillTheSimulator) {
  auto previous = std::signal(SIGPIPE, SIG_DFL);  // as in `basso sim grbl`
  for (const char* fault : {"alarm@1", "garble@1", "reset@1", "error@1:20"}) {
    SCOPED_TRACE(fault);
    GrblSimulatorOptions o;
    o.link = SimLink::tcp;
    o.baud = 115200;  // paced replies: most leave after the client is gone
    ASSERT_TRUE(apply_fault_spec(fault, o.faults));
    GrblSimulator sim(o);
    ASSERT_TRUE(sim.start());
    for (int round = 0; round < 10; ++round) {
      int fd = connect_to(port_of(sim));
      ASSERT_GE(fd, 0);
      const std::string burst = "G0X1\n" + std::string(200, '?');
      ASSERT_EQ(::send(fd, burst.data(), burst.size(), MSG_NOSIGNAL),
                static_cast<ssize_t>(burst.size()));
      linger hard{1, 0};  // close with RST, mostly before the simulator accepts: it reads the
      ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &hard, sizeof hard);  // queued bytes, and its
      ::close(fd);                                                  // replies meet EPIPE
      wait_for(sim, round + 1);
      wait_disconnected(sim);
    }
    // Still serving: a new client gets the power-on banner.
    int fd = connect_to(port_of(sim));
    ASSERT_GE(fd, 0);
    std::string got;
    char buf[256];
    for (int i = 0; i < 200 && got.find("Grbl") == std::string::npos; ++i) {
      timeval tv{0, 10000};
      ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0) got.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    EXPECT_NE(got.find("Grbl"), std::string::npos) << got;
    EXPECT_GE(sim.stats().connections, 11);
  }
  std::signal(SIGPIPE, previous);
}

}  // namespace
}  // namespace basso::sim
