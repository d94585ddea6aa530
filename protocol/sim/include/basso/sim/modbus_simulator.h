#pragma once
// The simulated Modbus controller: the controller side of the basso line-streaming protocol
// (docs/modbus.md) served with libmodbus over Modbus TCP (loopback or any address) or Modbus RTU
// on a pseudo-terminal. It takes lines from the slot ring, executes them with a motion model at
// `speed_factor` times real time, records every executed line in order, and injects faults: a
// response dropped after the request was applied, a delay, an exception (server busy), a
// disconnect, a line error, an alarm.
//
// In-process: start() spawns one thread that owns the socket/pty; stop() (or the destructor)
// joins it. All accessors are thread-safe. `basso sim modbus` wraps it for the command line.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/protocol/modbus_register_map.h"

namespace basso::sim {

struct ModbusFaults {
  // Fraction of requests applied but not answered (the master's response is lost), 0..1.
  double drop_response_ratio = 0.0;
  // Fraction of requests answered with exception 0x06 SERVER DEVICE BUSY, not applied, 0..1.
  double busy_ratio = 0.0;
  // Delay before every reply, ms (>= 0). Past the master's response timeout it looks like a drop.
  std::chrono::milliseconds reply_delay{0};
  // Close the client connection (without replying) on every n-th request, 0 = never (TCP only).
  int disconnect_every = 0;
  // The n-th executed line (1-based since start) fails with error_code; 0 = never. One-shot.
  std::uint32_t error_at_line = 0;
  std::uint16_t error_code = 3;  // GRBL error:3, invalid statement
  std::uint64_t seed = 1;        // for the drop / busy draws (deterministic runs)
};

struct ModbusSimulatorOptions {
  // TCP: listen address and port (0 = an ephemeral port; tcp_port() tells which).
  std::string tcp_host = "127.0.0.1";
  int tcp_port = 1502;
  // true: serve Modbus RTU on a new pty instead (pty_path() is the device a master opens).
  bool rtu = false;
  int unit_id = 1;  // Modbus unit id answered (RTU filters on it), 1..247
  int slot_count = protocol::modbus::kDefaultSlotCount;  // ring size, power of two 1..64
  std::uint16_t first_sequence = 0;  // next_sequence at power-on (tests: near the 16-bit wrap)
  // Motion time divisor: 1 = real time, 10 = ten times faster, 0 = lines execute instantly.
  double speed_factor = 1.0;
  // true: lines go through cam's GRBL-dialect interpreter (a line GRBL would reject fails with
  // GRBL's error number) and run-time planner; false: anything is accepted, positions from the
  // X/Y/Z words, zero time.
  bool interpret = true;
  double max_rate_mm_per_min = 5000;  // every axis, > 0 (as the GRBL simulator)
  double accel_mm_per_s2 = 500;       // every axis, > 0
  ModbusFaults faults;
};

struct ModbusSimulatorStats {
  std::uint64_t requests = 0;           // complete requests received
  std::uint64_t dropped_responses = 0;  // applied, not answered
  std::uint64_t busy_responses = 0;     // answered 0x06, not applied
  std::uint64_t exceptions = 0;         // other exceptions (illegal address...)
  std::uint64_t disconnects = 0;        // connections closed by fault injection
  std::uint64_t connections = 0;        // clients accepted
};

class ModbusSimulator {
 public:
  explicit ModbusSimulator(ModbusSimulatorOptions options = {});
  ~ModbusSimulator();
  ModbusSimulator(const ModbusSimulator&) = delete;
  ModbusSimulator& operator=(const ModbusSimulator&) = delete;

  // Binds / creates the pty, then serves on its own thread. invalid_argument for bad options,
  // io_error when the port or pty cannot be had.
  Result<void> start();
  void stop();

  int tcp_port() const;          // the bound port (TCP)
  std::string pty_path() const;  // the device to open (RTU)
  std::string describe() const;  // "modbus-tcp 127.0.0.1:40123 unit 1" / "modbus-rtu /dev/pts/7"

  std::vector<std::string> executed_lines() const;
  protocol::modbus::ModbusStatus status() const;
  ModbusSimulatorStats stats() const;

  void set_faults(const ModbusFaults& faults);
  void disconnect_client();  // close the current connection once (TCP)
  void raise_alarm(std::uint16_t code);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace basso::sim
