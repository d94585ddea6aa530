// The simulated GRBL controller's feed hold and overrides, driven on its own simulated clock:
// the harness steps from event to event (next_event_s), so times are exact, not sampled.
// Expected values come from the kinematics (v^2/(2a), v/a, trapezoids), not from the code.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/protocol/grbl_reply.h"
#include "basso/sim/grbl_controller.h"

namespace basso::sim {
namespace {

namespace grbl = protocol::grbl;

// A controller plus a character-counting sender (grbl's stream.py method), on a simulated clock.
class Harness {
 public:
  explicit Harness(GrblControllerOptions o) : c_(o) {
    c_.power_on(0);
    c_.take_output();
  }
  void queue(const std::vector<std::string>& lines) {
    todo_.insert(todo_.end(), lines.begin(), lines.end());
  }
  void realtime(char byte) {
    c_.receive(byte, t_);
    step(t_);
  }
  // Runs to `until` (s), stopping at every event the controller announces.
  void run_until(double until) {
    for (int guard = 0; guard < 1'000'000; ++guard) {
      step(t_);
      double next = c_.next_event_s();
      if (next > until) break;
      t_ = std::max(next, std::nextafter(t_, INFINITY));
    }
    t_ = std::max(t_, until);
    step(t_);
  }
  // Runs until every line is answered and the machine is Idle with an empty buffer; the time.
  double run_to_end(double limit = 1e5) {
    while (t_ < limit) {
      double next = c_.next_event_s();
      if (todo_.empty() && inflight_.empty() && std::isinf(next)) break;
      run_until(std::isinf(next) ? t_ + 1 : next);
    }
    return t_;
  }
  grbl::StatusReport status() {
    realtime('?');
    auto at = log_.rfind('<');
    auto reply = grbl::parse_reply(log_.substr(at, log_.find('>', at) + 1 - at));
    EXPECT_EQ(reply.kind, grbl::ReplyKind::status) << log_.substr(at);
    return reply.status;
  }
  double t() const { return t_; }
  GrblController& controller() { return c_; }
  int oks() const { return oks_; }
  const std::string& log() const { return log_; }

 private:
  void step(double now) {
    c_.advance(now);
    for (bool more = true; more;) {
      more = false;
      collect();
      while (!todo_.empty() && inflight_bytes_ + todo_.front().size() + 1 <= 128) {
        for (char b : todo_.front() + "\n") c_.receive(b, now);
        inflight_.push_back(todo_.front().size() + 1);
        inflight_bytes_ += inflight_.back();
        todo_.pop_front();
        more = true;
      }
      if (more) c_.advance(now);
    }
  }
  void collect() {
    std::string out = c_.take_output();
    log_ += out;
    partial_ += out;
    for (std::size_t at; (at = partial_.find("\r\n")) != std::string::npos;) {
      std::string line = partial_.substr(0, at);
      partial_.erase(0, at + 2);
      if (line != "ok" && !line.starts_with("error:")) continue;
      ASSERT_FALSE(inflight_.empty()) << "an answer with nothing in flight: " << line;
      ASSERT_EQ(line, "ok");
      ++oks_;
      inflight_bytes_ -= inflight_.front();
      inflight_.pop_front();
    }
  }

  GrblController c_;
  double t_ = 0;
  std::deque<std::string> todo_;
  std::deque<std::size_t> inflight_;
  std::size_t inflight_bytes_ = 0;
  int oks_ = 0;
  std::string log_, partial_;
};

GrblControllerOptions machine(double accel_mm_per_s2, double max_rate_mm_per_min = 5000) {
  GrblControllerOptions o;
  o.speed = 1;
  o.accel_mm_per_s2 = accel_mm_per_s2;
  o.max_rate_mm_per_min = max_rate_mm_per_min;
  return o;
}

void expect_at(const grbl::StatusReport& s, double x, double y, double z = 0) {
  ASSERT_TRUE(s.mpos);
  EXPECT_NEAR((*s.mpos)[0], x, 1e-3);
  EXPECT_NEAR((*s.mpos)[1], y, 1e-3);
  EXPECT_NEAR((*s.mpos)[2], z, 1e-3);
}

constexpr double kExact = 1e-9;  // s: the clock is event-exact; this is float rounding

TEST(SimGrblHold, FromFullFeedStopsAfterVSquaredOverTwoAInVOverA) {
  Harness h(machine(50));
  h.queue({"G1X60Y80F1200"});  // 100 mm along (0.6, 0.8)
  const double v = 20;         // mm/s
  const double a = 50 / 0.8;   // along the path: Y's limit binds (limit_value_by_axis_maximum)
  auto along = [&](double s) { expect_at(h.status(), 0.6 * s, 0.8 * s); };
  h.run_until(2.0);
  const double s0 = v * v / (2 * a) + v * (2.0 - v / a);  // accelerated, then cruised
  along(s0);
  h.realtime('!');
  auto s = h.status();
  EXPECT_EQ(s.state, grbl::MachineState::hold);
  EXPECT_EQ(s.sub_state, 1);
  EXPECT_NEAR(*s.feed_mm_per_min, 60 * v, 0.5);
  EXPECT_NEAR(h.controller().next_event_s() - 2.0, v / a, kExact);
  const double half = v / (2 * a);  // half way down the ramp
  h.run_until(2.0 + half);
  s = h.status();
  EXPECT_EQ(s.sub_state, 1);
  EXPECT_NEAR(*s.feed_mm_per_min, 60 * v / 2, 0.5);
  along(s0 + v * half - a * half * half / 2);
  h.realtime('~');  // grbl ignores a resume before the hold is complete
  h.run_until(2.0 + v / a - 1e-6);
  EXPECT_EQ(h.status().sub_state, 1);
  h.run_until(2.0 + v / a);
  s = h.status();
  EXPECT_EQ(s.state, grbl::MachineState::hold);
  EXPECT_EQ(s.sub_state, 0);
  EXPECT_EQ(*s.feed_mm_per_min, 0);
  along(s0 + v * v / (2 * a));  // on the path, v^2/(2a) further
  h.run_until(10);
  along(s0 + v * v / (2 * a));
  EXPECT_EQ(h.controller().stats().state, "Hold:0");
  h.realtime('~');
  EXPECT_EQ(h.status().state, grbl::MachineState::run);
  // The rest from rest: up to v, cruise, down to 0.
  const double rest = 100 - s0 - v * v / (2 * a);
  EXPECT_NEAR(h.run_to_end() - 10, 2 * v / a + (rest - v * v / a) / v, kExact);
  expect_at(h.status(), 60, 80);
  EXPECT_EQ(h.controller().stats().state, "Idle");
  EXPECT_EQ(h.controller().executed_lines(), std::vector<std::string>{"G1X60Y80F1200"});
}

TEST(SimGrblHold, DeceleratesAcrossBlocksAlongThePath) {
  Harness h(machine(50));
  std::vector<std::string> program;
  for (int i = 1; i <= 60; ++i) program.push_back("G1X" + std::to_string(i) + "F1200");
  h.queue(program);
  h.run_until(1.5);  // straight on: junctions at full speed; 4 + 20 * 1.1 = 26 mm
  h.realtime('!');
  double stop_s = h.controller().next_event_s();
  int guard = 0;
  while (h.status().sub_state == 1 && guard++ < 100) h.run_until(h.controller().next_event_s());
  EXPECT_NEAR(h.t() - 1.5, 0.4, kExact);  // four 1 mm blocks, one deceleration
  EXPECT_GT(h.t(), stop_s);
  expect_at(h.status(), 30, 0);
  int oks = h.oks();
  h.run_until(20);  // held: nothing moves, no line is parsed
  EXPECT_EQ(h.oks(), oks);
  expect_at(h.status(), 30, 0);
  h.realtime('~');
  h.run_to_end();
  expect_at(h.status(), 60, 0);
  EXPECT_EQ(h.controller().executed_lines(), program);
}

TEST(SimGrblHold, ResetThrowsAnAlarmOnlyWhileDecelerating) {
  for (bool wait_for_stop : {false, true}) {
    Harness h(machine(50));
    h.queue({"G1X100F1200"});
    h.run_until(2.0);
    h.realtime('!');
    if (wait_for_stop) h.run_until(3.0);
    h.realtime('\x18');
    bool alarm = h.log().find("ALARM:3") != std::string::npos;
    EXPECT_EQ(alarm, !wait_for_stop);
    EXPECT_EQ(h.controller().stats().state, wait_for_stop ? "Idle" : "Alarm");
  }
}

TEST(SimGrblHold, AtRestIsCompleteAtOnce) {
  Harness h(machine(50));
  h.realtime('!');
  EXPECT_EQ(h.controller().stats().state, "Hold:0");
  h.queue({"G1X10F600"});
  h.run_until(5);
  EXPECT_EQ(h.oks(), 0);  // the line waits in the RX buffer
  h.realtime('~');
  h.run_to_end();
  EXPECT_EQ(h.oks(), 1);
  expect_at(h.status(), 10, 0);
}

// Feed-only and rapid-only programs, with the time each takes on the simulated clock.
std::vector<std::string> zigzag(char code, double feed_scale) {
  std::vector<std::string> lines;
  char text[64];
  for (int i = 1; i <= 40; ++i) {
    std::snprintf(text, sizeof text, "G%cX%dY%d", code, 5 * i, (i % 2) * 20 + (i % 3) * 7);
    lines.push_back(text);
    if (code == '1') lines.back() += "F" + std::to_string(static_cast<int>(1200 * feed_scale));
  }
  return lines;
}

double run_time(GrblControllerOptions o, const std::vector<std::string>& program,
                std::string overrides = {}) {
  Harness h(o);
  for (char b : overrides) h.realtime(b);
  h.queue(program);
  double t = h.run_to_end();
  EXPECT_EQ(h.controller().executed_lines(), program);
  return t;
}

// Cross-check: with no hold and no override the simulated machine takes the time cam's run-time
// planner (the same GRBL model, planned offline) estimates for the program.
TEST(SimGrblOverride, PlainRunTimeAgreesWithCamsPlanner) {
  for (char code : {'0', '1'}) {
    std::string text;
    for (const auto& line : zigzag(code, 1)) text += line + "\n";
    auto toolpath = cam::read_gcode(text, cam::ReaderOptions{.dialect = cam::GcodeDialect::grbl});
    ASSERT_TRUE(toolpath);
    cam::MachineProfile profile;
    profile.max_rate_mm_per_min = {5000, 5000, 5000};
    profile.accel_mm_per_s2 = {50, 50, 50};
    profile.planner_blocks = 14;
    auto estimate = cam::estimate_run_time(*toolpath, profile);
    ASSERT_TRUE(estimate);
    EXPECT_NEAR(run_time(machine(50), zigzag(code, 1)), estimate->planned_s,
                1e-6 * estimate->planned_s);
  }
}

TEST(SimGrblOverride, HalfFeedDoublesAFeedOnlyProgram) {
  const std::string half(5, '\x92');  // 100 % - 5 * 10 %
  // With a stiff machine the time is all cruise: exactly twice.
  auto stiff = machine(1e7);
  EXPECT_NEAR(run_time(stiff, zigzag('1', 1), half) / run_time(stiff, zigzag('1', 1)), 2.0, 1e-4);
  // With acceleration it is the same program at half the programmed feeds, to the last event.
  auto soft = machine(50);
  EXPECT_NEAR(run_time(soft, zigzag('1', 1), half), run_time(soft, zigzag('1', 0.5)), 1e-6);
  // 200 % and 10 % clamp there.
  EXPECT_NEAR(run_time(stiff, zigzag('1', 1), std::string(15, '\x91')) * 2,
              run_time(stiff, zigzag('1', 1)), 1e-3);
  EXPECT_NEAR(run_time(stiff, zigzag('1', 1), std::string(12, '\x92')) / 10,
              run_time(stiff, zigzag('1', 1)), 1e-2);
}

TEST(SimGrblOverride, QuarterRapidQuadruplesRapids) {
  auto stiff = machine(1e7);
  EXPECT_NEAR(run_time(stiff, zigzag('0', 1), "\x97") / run_time(stiff, zigzag('0', 1)), 4.0, 1e-4);
  EXPECT_NEAR(run_time(stiff, zigzag('0', 1), "\x96") / run_time(stiff, zigzag('0', 1)), 2.0, 1e-4);
  // Same as a machine whose max rate is a quarter, with acceleration.
  EXPECT_NEAR(run_time(machine(50), zigzag('0', 1), "\x97"),
              run_time(machine(50, 1250), zigzag('0', 1)), 1e-6);
  // Rapid override leaves feeds alone, feed override leaves rapids alone.
  EXPECT_NEAR(run_time(stiff, zigzag('1', 1), "\x97"), run_time(stiff, zigzag('1', 1)), kExact);
  EXPECT_NEAR(run_time(stiff, zigzag('0', 1), "\x92\x92"), run_time(stiff, zigzag('0', 1)), kExact);
}

TEST(SimGrblOverride, ChangeMidBlockReplansTheRunningBlock) {
  Harness h(machine(50));
  h.queue({"G1X100F1200"});
  h.run_until(3.0);  // cruising at 20 mm/s, 56 mm done
  for (int i = 0; i < 5; ++i) h.realtime('\x92');
  auto s = h.status();
  ASSERT_TRUE(s.overrides_percent);  // shown at once after a change
  EXPECT_EQ(*s.overrides_percent, (std::array<int, 3>{50, 100, 100}));
  EXPECT_NEAR(*s.feed_mm_per_min, 1200, 0.5);
  h.run_until(3.1);
  EXPECT_NEAR(*h.status().feed_mm_per_min, 900, 0.5);  // decelerating at a to the new feed
  h.run_until(3.5);
  EXPECT_NEAR(*h.status().feed_mm_per_min, 600, 0.5);
  // 44 mm left: 3 mm down to 10 mm/s (0.2 s), 40 mm at 10 mm/s, 1 mm to stop (0.2 s).
  EXPECT_NEAR(h.run_to_end(), 3.0 + 0.2 + 4.0 + 0.2, kExact);
  expect_at(h.status(), 100, 0);
}

TEST(SimGrblOverride, RaiseMidBlockAcceleratesUpToTheCap) {
  Harness h(machine(50, 1800));  // 30 mm/s max rate caps 200 % of 20 mm/s
  h.queue({"G1X100F1200"});
  h.run_until(1.0);  // 16 mm done at 20 mm/s
  for (int i = 0; i < 10; ++i) h.realtime('\x91');
  h.run_until(1.2);
  EXPECT_NEAR(*h.status().feed_mm_per_min, 1800, 0.5);
  // 84 mm left: up 20->30 in 0.2 s (5 mm), down 30->0 in 0.6 s (9 mm), 70 mm at 30 mm/s.
  EXPECT_NEAR(h.run_to_end(), 1.0 + 0.2 + 70.0 / 30 + 0.6, kExact);
}

TEST(SimGrblOverride, SpindleChangesOnlyTheReportedSpeed) {
  const std::vector<std::string> program{"M3S500", "G1X50F600", "G1Y20", "M5"};
  auto o = machine(50);
  const double plain = run_time(o, program);
  EXPECT_NEAR(run_time(o, program, "\x9A\x9A\x9A"), plain, kExact);
  Harness h(o);
  h.queue({"M3S500", "G1X50F600"});
  h.run_until(1);
  for (char b : std::string("\x9A\x9A\x9A\x9C")) h.realtime(b);
  auto s = h.status();
  EXPECT_EQ(*s.spindle_rpm, 655);
  EXPECT_EQ(*s.overrides_percent, (std::array<int, 3>{100, 100, 131}));
  EXPECT_EQ(s.accessories, "S");
  for (int i = 0; i < 10; ++i) h.realtime('\x9A');  // 200 % at most, and $30 = 1000 rpm caps it
  EXPECT_EQ(*h.status().spindle_rpm, 1000);
  h.realtime('\x99');
  EXPECT_EQ(*h.status().spindle_rpm, 500);
}

TEST(SimGrblOverride, SoftResetRestoresOneHundredPercent) {
  Harness h(machine(50));
  h.realtime('\x92');
  h.realtime('\x97');
  h.realtime('\x9B');
  EXPECT_EQ(*h.status().overrides_percent, (std::array<int, 3>{90, 25, 90}));
  h.realtime('\x18');
  h.status();  // the reset's first report carries Ov: again
  EXPECT_NE(h.log().rfind("Ov:100,100,100"), std::string::npos);
}

// Property: holds, resumes and overrides at random times change when things happen, never what
// is executed or where the program ends.
TEST(SimGrblHoldOverride, ExecutedLinesAndEndPointAreTheSameWithAndWithoutThem) {
  std::mt19937 rng(20261214);
  const char overrides[] = {'\x90', '\x91', '\x92', '\x93', '\x94',
                            '\x95', '\x96', '\x97', '\x9A', '\x9B'};
  int holds = 0, changes = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<std::string> program;
    std::uniform_real_distribution<double> coord(-40, 40);
    std::uniform_int_distribution<int> kind(0, 9);
    char text[80];
    double x = 0, y = 0;
    for (int i = 0; i < 80; ++i) {
      int k = kind(rng);
      if (k == 1 && std::hypot(x, y) > 1) {  // half circle about the origin
        std::snprintf(text, sizeof text, "G2X%.3fY%.3fI%.3fJ%.3f", -x, -y, -x, -y);
        x = -x, y = -y;
      } else if (k == 2) {
        std::snprintf(text, sizeof text, "G4P0.%d", kind(rng));
      } else {
        x = coord(rng), y = coord(rng);
        if (k == 0)
          std::snprintf(text, sizeof text, "G0X%.3fY%.3fZ%.3f", x, y, coord(rng) / 8);
        else
          std::snprintf(text, sizeof text, "G1X%.3fY%.3fF%d", x, y, 300 + 200 * k);
      }
      program.push_back(text);
    }
    auto o = machine(trial % 2 ? 30 : 400);
    Harness plain(o);
    plain.queue(program);
    double plain_end = plain.run_to_end();
    auto plain_at = plain.status();

    Harness busy(o);
    busy.queue(program);
    std::uniform_real_distribution<double> gap(0.05, plain_end / 10);
    while (busy.oks() < static_cast<int>(program.size()) ||
           busy.controller().stats().state != "Idle") {
      ASSERT_LT(busy.t(), 100 * plain_end + 100) << "trial " << trial << " never finished";
      busy.run_until(busy.t() + gap(rng));
      if (kind(rng) < 3) {
        ++holds;
        busy.realtime('!');
        busy.run_until(busy.t() + gap(rng));
        while (busy.controller().stats().state == "Hold:1")
          busy.run_until(busy.controller().next_event_s());
        busy.realtime('~');
      } else {
        busy.realtime(overrides[kind(rng)]);
        ++changes;
      }
    }
    EXPECT_EQ(busy.controller().executed_lines(), program) << "trial " << trial;
    auto busy_at = busy.status();
    ASSERT_TRUE(busy_at.mpos && plain_at.mpos);
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_NEAR((*busy_at.mpos)[axis], (*plain_at.mpos)[axis], 1e-9);
  }
  EXPECT_GT(holds, 50);
  EXPECT_GT(changes, 100);
}

}  // namespace
}  // namespace basso::sim
