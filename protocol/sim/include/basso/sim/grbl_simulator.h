#pragma once
// The simulated GRBL controller on a real link: a pseudo-terminal (clients open pty_path() like
// a serial port) or a TCP listener. Owns one thread; start()/stop(). One client at a time; each
// new client gets a fresh power-on banner (an Arduino resets when its port opens). The daemon
// embeds it as a `sim` machine; `basso sim grbl` runs it from the command line; tests stream to it.
//
// Baud emulation: with baud > 0 bytes cross the link at baud/10 bytes/s in each direction (8N1 =
// 10 bits per byte), paced on the simulator's side — a pty has no rate of its own, and the bytes
// a sender wrote wait in the kernel as they would on the wire.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/sim/grbl_controller.h"
#include "basso/sim/grbl_faults.h"

namespace basso::sim {

enum class SimLink { pty, tcp };

struct GrblSimulatorOptions {
  SimLink link = SimLink::pty;
  std::string tcp_host = "127.0.0.1";  // listen address for SimLink::tcp
  std::uint16_t tcp_port = 0;          // 0 = any free port (see endpoint())
  unsigned baud = 115200;              // emulated wire rate, bit/s; 0 = no emulation
  // Extra delay before each reply burst leaves, ms, >= 0: a USB-serial adapter's latency (FTDI's
  // latency timer defaults to 16 ms; CH340 and the Uno's 16U2 add ~1–4 ms). 0 = none.
  double reply_latency_ms = 0;
  GrblControllerOptions controller;
  GrblFaults faults;
};

struct GrblSimulatorStats {
  GrblControllerStats controller;
  std::uint64_t wire_bytes_in = 0;   // bytes read from the link
  std::uint64_t wire_bytes_out = 0;  // bytes written to the link
  int connections = 0;               // clients seen so far
  bool client_connected = false;
};

class GrblSimulator {
 public:
  explicit GrblSimulator(GrblSimulatorOptions options = {});
  ~GrblSimulator();  // stop()
  GrblSimulator(const GrblSimulator&) = delete;
  GrblSimulator& operator=(const GrblSimulator&) = delete;

  // Opens the pty or the listener and starts the thread. io_error when that fails.
  Result<void> start();
  void stop();
  // The pty's slave path ("/dev/pts/7") or "127.0.0.1:PORT". A pty disconnect fault replaces the
  // pty (clients see EIO), so the path changes after one.
  std::string endpoint() const;

  GrblSimulatorStats stats() const;
  std::vector<std::string> executed_lines() const;

  // Faults by API, acting on the running controller.
  void set_faults(const GrblFaults& faults);
  void raise_alarm(int code);
  void reset();
  void disconnect();
  void set_silent(bool silent);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace basso::sim
