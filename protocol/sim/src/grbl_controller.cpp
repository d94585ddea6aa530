// The simulated GRBL controller: bytes in, lines parsed, answers out. See grbl_controller.h.
#include "basso/sim/grbl_controller.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "grbl_controller_impl.h"

namespace basso::sim {

GrblController::Impl::Impl(GrblControllerOptions o, GrblFaults f)
    : options(o), faults(f), settings{{0, "10"},     {1, "25"},    {10, "1"}, {11, "0.010"},
                                      {12, "0.002"}, {13, "0"},    {20, "0"}, {21, "0"},
                                      {22, "0"},     {30, "1000"}, {31, "0"}, {32, "0"}} {
  for (int axis = 0; axis < 3; ++axis) {
    auto pick = [](double per_axis, double all) { return per_axis > 0 ? per_axis : all; };
    profile.max_rate_mm_per_min[axis] =
        pick(options.axis_max_rate_mm_per_min[axis], options.max_rate_mm_per_min);
    profile.accel_mm_per_s2[axis] =
        pick(options.axis_accel_mm_per_s2[axis], options.accel_mm_per_s2);
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", profile.max_rate_mm_per_min[axis]);
    settings[110 + axis] = text;
    std::snprintf(text, sizeof text, "%.3f", profile.accel_mm_per_s2[axis]);
    settings[120 + axis] = text;
    settings[130 + axis] = "200.000";
  }
  if (options.junction_deviation_mm > 0)
    profile.junction_deviation_mm = options.junction_deviation_mm;
  char jd[32];
  std::snprintf(jd, sizeof jd, "%.3f", profile.junction_deviation_mm);
  settings[11] = jd;
  profile.planner_blocks = std::max(1, options.planner_blocks - 1);
  profile.rx_buffer_bytes = options.rx_buffer_bytes;
  new_planner({});
}

void GrblController::Impl::power_on(double now_s) {
  powered_at_s = last_wall_s = now_s;
  lines_since_power_on = 0;
  alarm_at_s_fired = false;
  soft_reset(now_s, false);
  if (options.alarm_at_power_on) {
    alarm = true;
    send("[MSG:'$H'|'$X' to unlock]");
  }
}

void GrblController::Impl::soft_reset(double now_s, bool from_realtime) {
  // grbl mc_reset: a reset while moving or decelerating into a hold loses position (ALARM:3
  // "abort during cycle"); a complete hold (Hold:0) keeps it.
  bool was_moving = from_realtime && options.speed > 0 && motion->moving() &&
                    motion->hold() != HoldPhase::complete;
  rx.clear();
  override_feed = override_rapid = override_spindle = 100;  // grbl main.c: defaults at every reset
  report_count = 0;
  new_planner(current_position());
  interpreter.reset(true);
  check_mode = false;
  dwell_pending = false;
  next_parse_wall_s = now_s;
  last_wall_s = now_s;
  ++stats.resets;
  if (was_moving) {
    alarm = true;
    send("ALARM:3");
  }
  out += "\r\nGrbl 1.1h ['$' for help]\r\n";
  if (alarm) send("[MSG:'$H'|'$X' to unlock]");
}

void GrblController::Impl::enter_alarm(int code) {
  alarm = true;
  rx.clear();  // grbl's reset flushes the serial buffer; lines in it get no answer
  new_planner(current_position());
  dwell_pending = false;
  send("ALARM:" + std::to_string(code));
}

bool GrblController::Impl::take_line(std::string& line) {
  auto end = std::find_if(rx.begin(), rx.end(), [](char c) { return c == '\n' || c == '\r'; });
  if (end == rx.end()) return false;
  line.clear();
  for (auto it = rx.begin(); it != end; ++it)
    if (!std::isspace(static_cast<unsigned char>(*it)))
      line.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(*it))));
  rx.erase(rx.begin(), end + 1);
  return true;
}

void GrblController::Impl::parse_lines(double now_s) {
  std::string line;
  // A feed hold suspends grbl's main loop (protocol_exec_rt_suspend): no line is parsed until the
  // hold is resumed or reset; bytes keep arriving in the RX buffer.
  while (!silent && !dwell_pending && !held()) {
    if (blocks_buffered() >= options.planner_blocks) return;  // planner full: wait for a block
    if (now_s < next_parse_wall_s) return;
    auto end = std::find_if(rx.begin(), rx.end(), [](char c) { return c == '\n' || c == '\r'; });
    if (end == rx.end()) return;
    // grbl treats "\r\n" as one line end: an empty line between them is skipped silently.
    if (end == rx.begin()) {
      rx.pop_front();
      continue;
    }
    take_line(line);
    if (faults.slow_ms_per_line > 0) next_parse_wall_s = now_s + faults.slow_ms_per_line / 1000.0;
    execute_line(line, now_s);
  }
}

void GrblController::Impl::execute_line(const std::string& line, double now_s) {
  if (line.front() == '$') {
    execute_system(line, now_s);
    return;
  }
  ++stats.lines_received;
  const int k = ++lines_since_power_on;
  if (k == faults.disconnect_at_line) {
    disconnect_request = true;
    silent = true;
    return;
  }
  if (k == faults.stop_answering_at_line) {
    silent = true;
    return;
  }
  if (k == faults.reset_at_line) {
    soft_reset(now_s, false);
    return;
  }
  if (k == faults.alarm_at_line) {
    enter_alarm(faults.alarm_code);
    return;
  }
  if (auto e = std::find_if(faults.errors.begin(), faults.errors.end(),
                            [k](const LineErrorFault& f) { return f.line == k; });
      e != faults.errors.end()) {
    ++stats.errors_sent;
    send("error:" + std::to_string(e->code));
    return;
  }
  if (alarm) {
    ++stats.errors_sent;
    send("error:9");  // G-code lock
    return;
  }
  execute_gcode(line);
  if (std::ranges::find(faults.garble_lines, k) != faults.garble_lines.end() &&
      out.ends_with("ok\r\n")) {
    out.resize(out.size() - 4);
    out += "o#k\r\n";
  }
}

void GrblController::Impl::execute_gcode(const std::string& line) {
  auto moves = interpreter.execute_line(line, static_cast<int>(stats.lines_received));
  if (!moves) {
    int code = interpreter.last_grbl_error();
    ++stats.errors_sent;
    send("error:" + std::to_string(code > 0 ? code : 1));
    return;
  }
  if (!check_mode) {
    bool has_dwell = std::any_of(moves->begin(), moves->end(),
                                 [](const cam::Move& m) { return m.kind == cam::MoveKind::dwell; });
    push_moves(*moves);
    executed.push_back(line);
    ++stats.lines_executed;
    if (has_dwell && motion_busy()) {  // mc_dwell: ok only after the buffer drains
      dwell_pending = true;
      return;
    }
  }
  send("ok");
}

}  // namespace basso::sim
