#pragma once
// Private: the state of the simulated GRBL controller (grbl_controller.cpp: bytes and lines;
// grbl_realtime.cpp: real-time commands, overrides and status reports; grbl_system.cpp: `$`
// commands; grbl_motion.h: planner and velocity profiles in machine time).

#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/sim/grbl_controller.h"
#include "grbl_motion.h"

namespace basso::sim {

struct GrblController::Impl {
  GrblControllerOptions options;
  GrblFaults faults;
  GrblControllerStats stats;
  std::vector<std::string> executed;

  std::deque<char> rx;  // serial RX ring (line bytes only)
  std::string out;
  bool alarm = false;
  bool check_mode = false;
  bool silent = false;
  bool disconnect_request = false;
  bool alarm_at_s_fired = false;
  int override_feed = 100, override_rapid = 100, override_spindle = 100;
  int report_count = 0;          // status reports since the last Ov: field
  int lines_since_power_on = 0;  // what fault line numbers count
  std::map<int, std::string> settings;

  // Motion: machine time advances at `speed` × wall time; GrblMotion holds and overrides it.
  cam::GcodeInterpreter interpreter{cam::ReaderOptions{.dialect = cam::GcodeDialect::grbl}};
  cam::MachineProfile profile;
  std::unique_ptr<GrblMotion> motion;
  double last_wall_s = 0;
  double powered_at_s = 0;
  double next_parse_wall_s = 0;  // slow-consumption fault gate
  bool dwell_pending = false;    // a G4's ok waits for the buffer to drain

  explicit Impl(GrblControllerOptions o, GrblFaults f);
  void power_on(double now_s);
  void soft_reset(double now_s, bool from_realtime);
  void realtime(char byte, double now_s);
  void override_command(unsigned char byte);
  void parse_lines(double now_s);
  bool take_line(std::string& line);
  void execute_line(const std::string& line, double now_s);
  void execute_gcode(const std::string& line);
  void execute_system(const std::string& line, double now_s);
  void enter_alarm(int code);
  void send(std::string_view text) { out.append(text).append("\r\n"); }
  std::string status_report();
  std::string state_name() const;

  double spindle_rpm_reported() const;

  // grbl_realtime.cpp: motion glue
  void new_planner(cam::Point3 at);  // empty buffer at `at`, current overrides
  void advance_motion(double now_s);
  int blocks_buffered() const { return motion->blocks(); }
  bool motion_busy() const { return blocks_buffered() > 0; }
  bool held() const { return motion->hold() != HoldPhase::none; }
  void push_moves(const std::vector<cam::Move>& moves);
  double next_block_end_wall_s(double now_s) const;
  cam::Point3 current_position() const { return motion->position(); }
  double current_feed_mm_per_min() const { return motion->speed_mm_per_s() * 60.0; }
};

}  // namespace basso::sim
