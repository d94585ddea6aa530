// The simulated controller's real-time side: `?` `!` `~` 0x18 and the overrides 0x90–0x9D, the
// status report, and the glue between the wall clock and the motion model (grbl_motion.h).
// Sources: grbl/protocol.c protocol_exec_rt_system, grbl/report.c report_realtime_status,
// grbl/spindle_control.c spindle_compute_pwm_value; gnea/grbl wiki "Grbl v1.1 Interface".
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "basso/protocol/grbl_realtime.h"
#include "grbl_controller_impl.h"

namespace basso::sim {
namespace rt = protocol::grbl::realtime;

std::string GrblController::Impl::state_name() const {
  if (alarm) return "Alarm";
  if (check_mode) return "Check";
  switch (motion->hold()) {
    case HoldPhase::decelerating:
      return "Hold:1";  // "Hold in-progress. Reset will throw an alarm."
    case HoldPhase::complete:
      return "Hold:0";  // "Hold complete. Ready to resume."
    case HoldPhase::none:
      break;
  }
  return motion->moving() ? "Run" : "Idle";  // grbl dwells (G4) in Idle
}

// grbl's sys.spindle_speed: the programmed S scaled by the spindle override, clamped to
// [$31, $30]; 0 when the spindle is off or S is 0. Motion never depends on it.
double GrblController::Impl::spindle_rpm_reported() const {
  const auto& state = interpreter.state();
  if (state.spindle == cam::SpindleState::off) return 0;
  auto setting = [&](int n) {
    auto it = settings.find(n);
    return it == settings.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
  };
  const double rpm_max = setting(30), rpm_min = setting(31);
  const double rpm = state.spindle_rpm * override_spindle / 100.0;
  if (rpm_min >= rpm_max || rpm >= rpm_max) return rpm_max;
  if (rpm <= rpm_min) return rpm == 0 ? 0 : rpm_min;
  return rpm;
}

std::string GrblController::Impl::status_report() {
  auto p = current_position();
  char text[200];
  int free_blocks = std::max(0, options.planner_blocks - blocks_buffered());
  int free_rx = options.rx_buffer_bytes - static_cast<int>(rx.size());
  // FS: the real-time rate (st_get_realtime_rate: the stepper's current speed, overrides and
  // ramps included) and the spindle speed.
  std::snprintf(text, sizeof text, "<%s|MPos:%.3f,%.3f,%.3f|Bf:%d,%d|FS:%.0f,%.0f",
                state_name().c_str(), p.x, p.y, p.z, free_blocks, free_rx,
                current_feed_mm_per_min(), spindle_rpm_reported());
  std::string report = text;
  if (report_count++ % 10 == 0) {  // every 10th report, and the first after an override change
    std::snprintf(text, sizeof text, "|WCO:0.000,0.000,0.000|Ov:%d,%d,%d", override_feed,
                  override_rapid, override_spindle);
    report += text;
    auto spindle = interpreter.state().spindle;
    if (spindle != cam::SpindleState::off)
      report += spindle == cam::SpindleState::cw ? "|A:S" : "|A:C";
  }
  return report + ">";
}

void GrblController::Impl::realtime(char byte, double now_s) {
  switch (byte) {
    case rt::status_query:
      send(status_report());
      return;
    case rt::feed_hold:  // ignored in Alarm and Check (protocol.c)
      if (!alarm && !check_mode) motion->feed_hold();
      return;
    case rt::cycle_resume:  // only a complete hold resumes (Hold:1 ignores it, as grbl)
      if (!alarm && !check_mode) motion->resume();
      return;
    case rt::soft_reset:
      soft_reset(now_s, true);
      return;
    default:
      override_command(static_cast<unsigned char>(byte));
  }
}

// Feed: 0x90 100 %, 0x91/0x92 ±10, 0x93/0x94 ±1, within 10..200 %. Rapid: 0x95 100, 0x96 50,
// 0x97 25 %. Spindle: 0x99 100 %, 0x9A/0x9B ±10, 0x9C/0x9D ±1, within 10..200 %. A feed or rapid
// change replans the buffer, the running block included; the spindle only changes the report.
void GrblController::Impl::override_command(unsigned char byte) {
  int feed = override_feed, rapid = override_rapid, spindle = override_spindle;
  switch (byte) {
    case 0x90:
      feed = 100;
      break;
    case 0x91:
      feed += 10;
      break;
    case 0x92:
      feed -= 10;
      break;
    case 0x93:
      feed += 1;
      break;
    case 0x94:
      feed -= 1;
      break;
    case 0x95:
      rapid = 100;
      break;
    case 0x96:
      rapid = 50;
      break;
    case 0x97:
      rapid = 25;
      break;
    case 0x99:
      spindle = 100;
      break;
    case 0x9A:
      spindle += 10;
      break;
    case 0x9B:
      spindle -= 10;
      break;
    case 0x9C:
      spindle += 1;
      break;
    case 0x9D:
      spindle -= 1;
      break;
    default:
      return;  // other real-time bytes (safety door, jog cancel, toggles): not modelled
  }
  feed = std::clamp(feed, 10, 200);
  spindle = std::clamp(spindle, 10, 200);
  if (feed != override_feed || rapid != override_rapid) {
    override_feed = feed;
    override_rapid = rapid;
    motion->set_overrides(feed, rapid);
    report_count = 0;
  }
  if (spindle != override_spindle) {
    override_spindle = spindle;
    report_count = 0;
  }
}

// ---- motion glue -------------------------------------------------------------------------------

void GrblController::Impl::new_planner(cam::Point3 at) {
  motion = std::make_unique<GrblMotion>(profile, at);
  motion->set_overrides(override_feed, override_rapid);
}

void GrblController::Impl::advance_motion(double now_s) {
  double dt = std::max(0.0, now_s - last_wall_s);
  last_wall_s = now_s;
  if (alarm) return;
  if (options.speed <= 0) {  // instant machine: whatever is buffered is done unless held
    if (!held()) motion->complete_all();
    return;
  }
  motion->advance(dt * options.speed);
}

void GrblController::Impl::push_moves(const std::vector<cam::Move>& moves) {
  for (const auto& move : moves) motion->push(move);
  if (options.speed <= 0 && !held()) motion->complete_all();
}

double GrblController::Impl::next_block_end_wall_s(double now_s) const {
  if (alarm || options.speed <= 0) return std::numeric_limits<double>::infinity();
  return now_s + motion->time_to_event_s() / options.speed;
}

}  // namespace basso::sim
