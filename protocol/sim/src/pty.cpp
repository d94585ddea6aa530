#include "basso/sim/pty.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace basso::sim {

Result<Pty> Pty::open() {
  Pty pty;
  pty.master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (pty.master_fd_ < 0)
    return fail(ErrorCode::io_error, std::string("posix_openpt: ") + std::strerror(errno));
  if (::grantpt(pty.master_fd_) != 0 || ::unlockpt(pty.master_fd_) != 0)
    return fail(ErrorCode::io_error, std::string("grantpt/unlockpt: ") + std::strerror(errno));
  char name[128];
  if (::ptsname_r(pty.master_fd_, name, sizeof name) != 0)
    return fail(ErrorCode::io_error, std::string("ptsname: ") + std::strerror(errno));
  pty.slave_path_ = name;
  int slave = ::open(name, O_RDWR | O_NOCTTY);
  if (slave < 0)
    return fail(ErrorCode::io_error, "cannot open " + pty.slave_path_, pty.slave_path_);
  termios tio{};
  ::tcgetattr(slave, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave, TCSANOW, &tio);
  ::close(slave);  // from now on POLLHUP on the master means "no client"
  ::fcntl(pty.master_fd_, F_SETFL, ::fcntl(pty.master_fd_, F_GETFL) | O_NONBLOCK);
  return pty;
}

Pty::~Pty() { close(); }

Pty::Pty(Pty&& other) noexcept
    : master_fd_(std::exchange(other.master_fd_, -1)), slave_path_(std::move(other.slave_path_)) {}

Pty& Pty::operator=(Pty&& other) noexcept {
  if (this != &other) {
    close();
    master_fd_ = std::exchange(other.master_fd_, -1);
    slave_path_ = std::move(other.slave_path_);
  }
  return *this;
}

bool Pty::peer_open() const {
  if (master_fd_ < 0) return false;
  pollfd p{master_fd_, 0, 0};
  ::poll(&p, 1, 0);
  return (p.revents & POLLHUP) == 0;
}

void Pty::close() {
  if (master_fd_ >= 0) ::close(master_fd_);
  master_fd_ = -1;
}

}  // namespace basso::sim
