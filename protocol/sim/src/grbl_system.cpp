// The simulated controller's `$` system commands and its public face.
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "basso/protocol/grbl_realtime.h"
#include "grbl_controller_impl.h"

namespace basso::sim {

void GrblController::Impl::execute_system(const std::string& line, double now_s) {
  if (line == "$") {
    send("[HLP:$$ $# $G $I $N $x=val $Nx=line $J=line $SLP $C $X $H ~ ! ? ctrl-x]");
  } else if (line == "$$") {
    for (const auto& [number, value] : settings) send("$" + std::to_string(number) + "=" + value);
  } else if (line == "$I") {
    send("[VER:1.1h.20190830:basso-sim]");
    send("[OPT:V," + std::to_string(options.planner_blocks) + "," +
         std::to_string(options.rx_buffer_bytes) + "]");
  } else if (line == "$G") {
    send("[GC:G0 G54 G17 G21 G90 G94 M5 M9 T0 F0 S0]");
  } else if (line == "$#") {
    for (const char* name : {"G54", "G55", "G56", "G57", "G58", "G59", "G28", "G30", "G92"})
      send(std::string("[") + name + ":0.000,0.000,0.000]");
    send("[TLO:0.000]");
    send("[PRB:0.000,0.000,0.000:0]");
  } else if (line == "$N") {
    send("$N0=");
    send("$N1=");
  } else if (line == "$C") {
    if (alarm) {
      send("error:9");
      return;
    }
    if (check_mode) {  // leaving check mode: message, ok, then a soft reset (grbl system.c)
      send("[MSG:Disabled]");
      send("ok");
      soft_reset(now_s, false);
      return;
    }
    if (motion_busy()) {
      send("error:8");
      return;
    }
    check_mode = true;
    send("[MSG:Enabled]");
  } else if (line == "$X") {
    if (alarm) send("[MSG:Caution: Unlocked]");
    alarm = false;
  } else if (line == "$H") {  // instant homing: machine zero, unlocked
    if (motion_busy()) {
      send("error:8");
      return;
    }
    alarm = false;
    interpreter.reset(false);
    new_planner({});
  } else if (line.starts_with("$J=")) {
    if (alarm) {
      send("error:9");
      return;
    }
    execute_gcode("G1" + line.substr(3));
    return;
  } else if (line.size() > 1 && std::isdigit(static_cast<unsigned char>(line[1])) &&
             line.find('=') != std::string::npos) {
    int number = 0;
    auto eq = line.find('=');
    auto [ptr, ec] = std::from_chars(line.data() + 1, line.data() + eq, number);
    if (ec != std::errc{} || ptr != line.data() + eq || eq + 1 == line.size()) {
      send("error:3");
      return;
    }
    settings[number] = line.substr(eq + 1);
  } else {
    send("error:3");  // invalid statement
    return;
  }
  send("ok");
}

// ---- public face -------------------------------------------------------------------------------

GrblController::GrblController(GrblControllerOptions options, GrblFaults faults)
    : impl_(std::make_unique<Impl>(options, faults)) {}
GrblController::~GrblController() = default;
GrblController::GrblController(GrblController&&) noexcept = default;
GrblController& GrblController::operator=(GrblController&&) noexcept = default;

void GrblController::power_on(double now_s) { impl_->power_on(now_s); }

void GrblController::receive(char byte, double now_s) {
  auto& s = *impl_;
  ++s.stats.bytes_received;
  if (s.silent) return;
  if (protocol::grbl::realtime::is_realtime(byte)) {
    s.advance_motion(now_s);
    s.realtime(byte, now_s);
    return;
  }
  if (static_cast<int>(s.rx.size()) >= s.options.rx_buffer_bytes) {
    ++s.stats.rx_overflow_bytes;  // grbl's serial ISR drops it
    return;
  }
  s.rx.push_back(byte);
}

void GrblController::advance(double now_s) {
  auto& s = *impl_;
  if (s.silent) return;
  s.advance_motion(now_s);
  if (s.dwell_pending && !s.motion_busy()) {
    s.dwell_pending = false;
    s.send("ok");
  }
  if (s.faults.alarm_at_s >= 0 && !s.alarm_at_s_fired &&
      now_s - s.powered_at_s >= s.faults.alarm_at_s) {
    s.alarm_at_s_fired = true;
    s.enter_alarm(s.faults.alarm_code);
  }
  s.parse_lines(now_s);
}

std::string GrblController::take_output() { return std::exchange(impl_->out, {}); }

double GrblController::next_event_s() const {
  const auto& s = *impl_;
  double t = std::numeric_limits<double>::infinity();
  if (s.silent) return t;
  t = std::min(t, s.next_block_end_wall_s(s.last_wall_s));
  if (s.faults.alarm_at_s >= 0 && !s.alarm_at_s_fired)
    t = std::min(t, s.powered_at_s + s.faults.alarm_at_s);
  if (s.next_parse_wall_s > s.last_wall_s && !s.rx.empty()) t = std::min(t, s.next_parse_wall_s);
  return t;
}

bool GrblController::take_disconnect_request() {
  return std::exchange(impl_->disconnect_request, false);
}
bool GrblController::silent() const { return impl_->silent; }
void GrblController::set_faults(const GrblFaults& faults) { impl_->faults = faults; }
void GrblController::raise_alarm(int code, double now_s) {
  impl_->advance_motion(now_s);
  impl_->enter_alarm(code);
}
void GrblController::reset(double now_s) { impl_->soft_reset(now_s, false); }
void GrblController::set_silent(bool silent) { impl_->silent = silent; }

GrblControllerStats GrblController::stats() const {
  auto s = impl_->stats;
  s.state = impl_->state_name();
  return s;
}

const std::vector<std::string>& GrblController::executed_lines() const { return impl_->executed; }

}  // namespace basso::sim
