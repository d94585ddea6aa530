#pragma once
// The simulated GRBL 1.1 controller's firmware: a pure model fed with the bytes arriving on its
// serial line and the time, producing the bytes it sends back. GrblSimulator puts it on a pty or
// a TCP socket; tests may drive it directly.
//
// Behaves like grbl where senders get hurt:
//  - a serial RX buffer of rx_buffer_bytes (128) that DROPS bytes arriving when it is full and
//    counts them (grbl serial.c: the ISR discards on a full ring);
//  - real-time bytes (`?` `!` `~` 0x18, 0x80+) act at once, never enter the RX buffer;
//  - lines are parsed with basso's GRBL-dialect G-code interpreter; a motion line is taken (and
//    answered ok) only while the planner holds fewer than planner_blocks blocks; blocks run on
//    the time line of cam's acceleration-aware MotionPlanner, scaled by `speed`;
//  - `G4` answers ok only once all motion before it and the dwell are done (mc_dwell syncs);
//  - `$$ $I $G $# $C $X $H $N=V` and alarms (error:9 while locked).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "basso/sim/grbl_faults.h"

namespace basso::sim {

struct GrblControllerOptions {
  int rx_buffer_bytes = 128;  // serial RX ring, bytes (grbl RX_BUFFER_SIZE), 16..4096
  int planner_blocks = 15;    // motion blocks buffered (grbl BLOCK_BUFFER_SIZE - 1), 2..1000
  // Motion time scale: 10 = ten times faster than the machine would move; 0 = instant (every
  // block done the moment it is planned — "the machine is not the bottleneck").
  double speed = 1.0;
  double max_rate_mm_per_min = 5000;  // every axis ($110–$112), > 0
  double accel_mm_per_s2 = 500;       // every axis ($120–$122), > 0
  // Per-axis limits (X, Y, Z) where > 0; an axis left at 0 takes the single value above.
  std::array<double, 3> axis_max_rate_mm_per_min{};  // $110–$112, mm/min
  std::array<double, 3> axis_accel_mm_per_s2{};      // $120–$122, mm/s^2
  double junction_deviation_mm = 0.01;               // $11, mm, > 0
  bool alarm_at_power_on = false;  // start locked, as grbl with homing enabled ($22=1)
};

struct GrblControllerStats {
  std::uint64_t bytes_received = 0;     // every byte that arrived, real-time ones included
  std::uint64_t rx_overflow_bytes = 0;  // bytes dropped because the RX buffer was full
  std::uint64_t lines_received = 0;     // G-code lines parsed (ok, error or faulted)
  std::uint64_t lines_executed = 0;     // G-code lines accepted (answered ok) into the planner
  std::uint64_t errors_sent = 0;
  std::uint64_t resets = 0;  // banners printed
  std::string state;         // "Idle", "Run", "Hold:0", "Alarm", "Check"
};

class GrblController {
 public:
  explicit GrblController(GrblControllerOptions options = {}, GrblFaults faults = {});
  ~GrblController();
  GrblController(GrblController&&) noexcept;
  GrblController& operator=(GrblController&&) noexcept;

  // The link opened (DTR reset on an Arduino): reset and print the banner. Times are wall
  // seconds on any monotonic scale, never decreasing.
  void power_on(double now_s);
  // One byte arrived on the wire.
  void receive(char byte, double now_s);
  // Runs the parser and the motion up to now_s.
  void advance(double now_s);
  // Bytes to send back (drained).
  std::string take_output();
  // Earliest time advance() has something to do (a block ends, a slow line, a timed alarm).
  double next_event_s() const;

  // Faults: the link should be dropped now (drained); the controller no longer answers.
  bool take_disconnect_request();
  bool silent() const;
  void set_faults(const GrblFaults& faults);
  // Immediate faults by API.
  void raise_alarm(int code, double now_s);
  void reset(double now_s);
  void set_silent(bool silent);

  GrblControllerStats stats() const;
  // Every G-code line executed (answered ok outside check mode), in order, as received
  // (without '\n', spaces removed, upper-cased as grbl does).
  const std::vector<std::string>& executed_lines() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace basso::sim
