#include "basso/sim/grbl_simulator.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include "basso/sim/pty.h"

namespace basso::sim {
namespace {

double wall_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Pacing: a byte budget grows at baud/10 bytes/s while bytes are waiting to cross; it is spent
// by reading (or writing) that many bytes. When the sender had nothing waiting the wire was idle,
// so the budget restarts from zero. The cap (128 bytes, ~11 ms at 115200) lets a late wake-up of
// this thread catch up as a UART's hardware would have kept receiving meanwhile.
constexpr double kMaxCreditBytes = 128;
constexpr double kWakeBytes = 4;  // wait until at least this many bytes could have crossed

}  // namespace

struct GrblSimulator::Impl {
  GrblSimulatorOptions options;
  mutable std::mutex mutex;
  GrblController controller;
  GrblSimulatorStats stats;
  Pty pty;
  int listen_fd = -1;
  int client_fd = -1;  // tcp client, or the pty master while a client has the slave open
  std::uint16_t bound_port = 0;
  std::string pending_out;
  std::deque<std::pair<double, std::string>> delayed_out;  // (ready at, bytes): adapter latency
  double in_budget = 0, out_budget = 0, last_s = 0, next_split_write_s = 0;
  bool drop_requested = false;
  std::atomic<bool> stop{false};
  std::thread thread;

  explicit Impl(GrblSimulatorOptions o)
      : options(std::move(o)), controller(options.controller, options.faults) {}

  double rate() const { return options.baud / 10.0; }
  bool paced() const { return options.baud > 0; }

  Result<void> open_link();
  void run();
  bool wait_for_client();
  void connect_client(double now);
  void drop_client();
  void pump(double now);
  void wait(double now);
  // Writes to the client; a TCP client that has gone away gives EPIPE, never SIGPIPE (which would
  // kill `basso sim grbl --tcp`: issue 18 item 6).
  ssize_t put(const char* data, std::size_t n) const {
    if (options.link == SimLink::tcp) return ::send(client_fd, data, n, MSG_NOSIGNAL);
    return ::write(client_fd, data, n);
  }
};

Result<void> GrblSimulator::Impl::open_link() {
  if (options.link == SimLink::pty) {
    auto p = Pty::open();
    if (!p) return std::unexpected(p.error());
    pty = std::move(*p);
    return {};
  }
  listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  int yes = 1;
  ::setsockopt(listen_fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(options.tcp_port);
  if (::inet_pton(AF_INET, options.tcp_host.c_str(), &addr.sin_addr) != 1)
    return fail(ErrorCode::invalid_argument, "'" + options.tcp_host + "' is not an IPv4 address");
  if (::bind(listen_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd, 1) != 0)
    return fail(ErrorCode::io_error, "cannot listen on " + options.tcp_host + ":" +
                                         std::to_string(options.tcp_port) + ": " +
                                         std::strerror(errno));
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
  bound_port = ntohs(addr.sin_port);
  return {};
}

bool GrblSimulator::Impl::wait_for_client() {
  if (options.link == SimLink::pty) {
    if (!pty.peer_open()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      return false;
    }
    client_fd = pty.master_fd();
    return true;
  }
  pollfd p{listen_fd, POLLIN, 0};
  if (::poll(&p, 1, 5) <= 0) return false;
  int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd < 0) return false;
  int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  client_fd = fd;
  return true;
}

void GrblSimulator::Impl::connect_client(double now) {
  std::lock_guard lock(mutex);
  stats.connections++;
  stats.client_connected = true;
  pending_out.clear();
  delayed_out.clear();
  in_budget = out_budget = 0;
  last_s = now;
  controller.set_silent(false);
  controller.power_on(now);
}

void GrblSimulator::Impl::drop_client() {
  // caller holds the mutex
  stats.client_connected = false;
  if (options.link == SimLink::tcp) {
    ::close(client_fd);
  } else if (drop_requested) {  // a fault: hang up on the client by replacing the pty
    pty.close();
    if (auto p = Pty::open()) pty = std::move(*p);
  }
  client_fd = -1;
  drop_requested = false;
  pending_out.clear();
}

void GrblSimulator::Impl::pump(double now) {
  std::lock_guard lock(mutex);
  double dt = std::max(0.0, now - last_s);
  last_s = now;
  if (paced()) {
    in_budget = std::min(in_budget + dt * rate(), kMaxCreditBytes);
    out_budget = pending_out.empty() ? 0.0 : std::min(out_budget + dt * rate(), kMaxCreditBytes);
  }
  // Input: as much as the wire rate allows (a silent controller reads nothing).
  char buffer[4096];
  std::size_t want = paced() ? static_cast<std::size_t>(in_budget) : sizeof buffer;
  if (controller.silent()) want = 0;
  if (want > 0) {
    ssize_t got = ::read(client_fd, buffer, std::min(want, sizeof buffer));
    if (got > 0) {
      stats.wire_bytes_in += got;
      if (paced()) in_budget = static_cast<std::size_t>(got) < want ? 0.0 : in_budget - got;
      for (ssize_t i = 0; i < got; ++i) controller.receive(buffer[i], now);
    } else if (got == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      drop_client();  // the client closed (EOF on tcp, EIO on a pty)
      return;
    } else {
      in_budget = 0;  // nothing waiting: the wire is idle
    }
  }
  controller.advance(now);
  if (controller.take_disconnect_request() || drop_requested) {
    // What the controller said before it hung up still goes out (as a UART drains).
    for (auto& [at, bytes] : delayed_out) pending_out += bytes;
    delayed_out.clear();
    pending_out += controller.take_output();
    if (!pending_out.empty()) (void)put(pending_out.data(), pending_out.size());
    drop_requested = true;
    drop_client();
    return;
  }
  if (std::string said = controller.take_output(); !said.empty())
    delayed_out.emplace_back(now + options.reply_latency_ms / 1000.0, std::move(said));
  while (!delayed_out.empty() && delayed_out.front().first <= now) {
    pending_out += delayed_out.front().second;
    delayed_out.pop_front();
  }
  // Output, paced; a split-reply fault writes each burst in two pieces 2 ms apart.
  if (!pending_out.empty() && now >= next_split_write_s) {
    std::size_t n = pending_out.size();
    if (paced()) n = std::min(n, static_cast<std::size_t>(out_budget));
    if (options.faults.split_replies && n > 1) {
      n = (n + 1) / 2;
      next_split_write_s = now + 0.002;
    }
    if (n > 0) {
      const ssize_t sent = put(pending_out.data(), n);
      if (sent > 0) {
        stats.wire_bytes_out += sent;
        if (paced()) out_budget -= sent;
        pending_out.erase(0, sent);
      } else if (sent < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        drop_client();  // the client went away (EPIPE / ECONNRESET on tcp, EIO on a pty)
      }
    }
  }
}

void GrblSimulator::Impl::wait(double now) {
  double timeout_s = 0.010;
  short events = 0;
  {
    std::lock_guard lock(mutex);
    if (client_fd < 0) return;
    timeout_s = std::min(timeout_s, std::max(0.0, controller.next_event_s() - now));
    if (!delayed_out.empty())
      timeout_s = std::min(timeout_s, std::max(0.0, delayed_out.front().first - now));
    bool can_read = !paced() || in_budget >= 1;
    if (can_read && !controller.silent())
      events |= POLLIN;
    else if (paced())
      timeout_s = std::min(timeout_s, (kWakeBytes - in_budget) / rate());
    if (!pending_out.empty()) {
      if (paced() && out_budget < 1)
        timeout_s = std::min(timeout_s, (kWakeBytes - out_budget) / rate());
      else if (now < next_split_write_s)
        timeout_s = std::min(timeout_s, next_split_write_s - now);
      else
        events |= POLLOUT;
    }
  }
  pollfd p{client_fd, events, 0};
  timespec ts{0, static_cast<long>(timeout_s * 1e9)};
  ::ppoll(&p, 1, &ts, nullptr);
}

void GrblSimulator::Impl::run() {
  while (!stop) {
    if (client_fd < 0) {
      if (wait_for_client()) connect_client(wall_s());
      continue;
    }
    pump(wall_s());
    if (client_fd >= 0) wait(wall_s());
  }
}

GrblSimulator::GrblSimulator(GrblSimulatorOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

GrblSimulator::~GrblSimulator() { stop(); }

Result<void> GrblSimulator::start() {
  if (impl_->thread.joinable())
    return fail(ErrorCode::conflict, "the simulator is already running");
  if (auto ok = impl_->open_link(); !ok) return ok;
  impl_->stop = false;
  impl_->thread = std::thread([this] { impl_->run(); });
  return {};
}

void GrblSimulator::stop() {
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
  if (impl_->options.link == SimLink::tcp) {
    if (impl_->client_fd >= 0) ::close(impl_->client_fd);
    if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
    impl_->client_fd = impl_->listen_fd = -1;
  }
  impl_->pty.close();
}

std::string GrblSimulator::endpoint() const {
  std::lock_guard lock(impl_->mutex);
  if (impl_->options.link == SimLink::pty) return impl_->pty.slave_path();
  return impl_->options.tcp_host + ":" + std::to_string(impl_->bound_port);
}

GrblSimulatorStats GrblSimulator::stats() const {
  std::lock_guard lock(impl_->mutex);
  auto s = impl_->stats;
  s.controller = impl_->controller.stats();
  return s;
}

std::vector<std::string> GrblSimulator::executed_lines() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->controller.executed_lines();
}

void GrblSimulator::set_faults(const GrblFaults& faults) {
  std::lock_guard lock(impl_->mutex);
  impl_->options.faults = faults;
  impl_->controller.set_faults(faults);
}

void GrblSimulator::raise_alarm(int code) {
  std::lock_guard lock(impl_->mutex);
  impl_->controller.raise_alarm(code, wall_s());
}

void GrblSimulator::reset() {
  std::lock_guard lock(impl_->mutex);
  impl_->controller.reset(wall_s());
}

void GrblSimulator::disconnect() {
  std::lock_guard lock(impl_->mutex);
  impl_->drop_requested = true;
}

void GrblSimulator::set_silent(bool silent) {
  std::lock_guard lock(impl_->mutex);
  impl_->controller.set_silent(silent);
}

}  // namespace basso::sim
