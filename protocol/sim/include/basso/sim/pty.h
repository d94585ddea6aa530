#pragma once
// A pseudo-terminal pair for the simulators (shared by the GRBL and Modbus simulators): the
// simulator keeps the master side; clients open slave_path() as if it were /dev/ttyUSB0. The
// slave is put in raw mode (cfmakeraw) at creation, so nothing is echoed or translated even
// before a client sets its own termios. A pty has no baud rate of its own: simulators that need
// one pace their reads and writes on the master.

#include <string>

#include "basso/base/error.h"

namespace basso::sim {

class Pty {
 public:
  // posix_openpt + grantpt + unlockpt; io_error on failure. The master is non-blocking.
  static Result<Pty> open();
  Pty() = default;
  ~Pty();
  Pty(Pty&& other) noexcept;
  Pty& operator=(Pty&& other) noexcept;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  int master_fd() const { return master_fd_; }
  const std::string& slave_path() const { return slave_path_; }
  // True while some process has the slave open (the master does not report POLLHUP).
  bool peer_open() const;
  void close();

 private:
  int master_fd_ = -1;
  std::string slave_path_;
};

}  // namespace basso::sim
