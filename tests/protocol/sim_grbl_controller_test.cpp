// The simulated GRBL controller's firmware model, driven byte by byte with explicit times.
#include "basso/sim/grbl_controller.h"

#include <gtest/gtest.h>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/protocol/grbl_reply.h"

namespace basso::sim {
namespace {

namespace grbl = protocol::grbl;

struct Fw {
  GrblController c;
  double t = 0;
  explicit Fw(GrblControllerOptions o = {}, GrblFaults f = {}) : c(o, f) {
    c.power_on(t);
    c.take_output();
  }
  std::string send(std::string_view bytes, double dt = 0) {
    for (char b : bytes) c.receive(b, t);
    t += dt;
    c.advance(t);
    return c.take_output();
  }
  std::string run_for(double dt) {
    t += dt;
    c.advance(t);
    return c.take_output();
  }
};

// What the simulator must answer for a bad line: the error number basso's GRBL-dialect
// interpreter assigns it (the interpreter's own tests check those numbers against GRBL).
std::string grbl_error_for(std::string_view line) {
  cam::GcodeInterpreter interpreter(cam::ReaderOptions{.dialect = cam::GcodeDialect::grbl});
  EXPECT_FALSE(interpreter.execute_line(line, 1));
  int n = interpreter.last_grbl_error();
  return "error:" + std::to_string(n > 0 ? n : 1);
}

int count(std::string_view text, std::string_view what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string_view::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SimGrblController, BannerOnPowerOnAndInfo) {
  GrblController c;
  c.power_on(0);
  EXPECT_NE(c.take_output().find("Grbl 1.1h ['$' for help]"), std::string::npos);
  for (char b : std::string("$I\n")) c.receive(b, 0);
  c.advance(0);
  std::string out = c.take_output();
  EXPECT_NE(out.find("[OPT:V,15,128]\r\nok\r\n"), std::string::npos) << out;
}

TEST(SimGrblController, RxBufferDropsBytesOnOverflowAndCountsThem) {
  Fw fw;
  fw.send(std::string(200, 'X'));  // no line end: nothing can be parsed to make room
  EXPECT_EQ(fw.c.stats().rx_overflow_bytes, 72u);
}

TEST(SimGrblController, AnswersInOrderAndRecordsExecutedLines) {
  GrblControllerOptions o;
  o.speed = 0;
  Fw fw(o);
  std::string out = fw.send("G1X1F100\nG5X1\nG0 y2\n");
  EXPECT_EQ(out, "ok\r\n" + grbl_error_for("G5X1") + "\r\nok\r\n");
  EXPECT_EQ(fw.c.executed_lines(), (std::vector<std::string>{"G1X1F100", "G0Y2"}));
}

TEST(SimGrblController, PlannerHoldsFifteenBlocksThenWaits) {
  Fw fw;  // speed 1, 5000 mm/min, 500 mm/s^2
  std::string program;
  for (int i = 1; i <= 20; ++i) program += "G1X" + std::to_string(i * 10) + "F600\n";
  std::string out = fw.send(program.substr(0, 120));  // RX-sized chunk
  out += fw.send(program.substr(120));                // the rest overflows partly; irrelevant here
  EXPECT_EQ(count(out, "ok"), 15);  // 15 blocks buffered; the 16th waits for the first to finish
  out = fw.run_for(1.2);            // 10 mm at 10 mm/s ≈ 1 s plus acceleration
  EXPECT_GE(count(out, "ok"), 1);
}

TEST(SimGrblController, StatusReportParsesAndShowsMotion) {
  Fw fw;
  fw.send("G1X100F600\n");
  std::string out = fw.send("?", 0.5);
  out += fw.send("?");
  auto last = out.substr(out.rfind('<'));
  last = last.substr(0, last.find('\r'));
  auto r = grbl::parse_reply(last);
  ASSERT_EQ(r.kind, grbl::ReplyKind::status) << last;
  EXPECT_EQ(r.status.state, grbl::MachineState::run);
  ASSERT_TRUE(r.status.mpos);
  EXPECT_GT((*r.status.mpos)[0], 0.5);
  EXPECT_LT((*r.status.mpos)[0], 100);
  EXPECT_EQ(r.status.planner_blocks_free, 14);
}

TEST(SimGrblController, FeedHoldFreezesAndResumeContinues) {
  Fw fw;
  fw.send("G1X10F600\n", 0.2);
  fw.send("!");
  fw.run_for(5);
  EXPECT_EQ(fw.c.stats().state, "Hold:0");
  fw.send("~");
  fw.run_for(5);
  EXPECT_EQ(fw.c.stats().state, "Idle");
}

TEST(SimGrblController, DwellPausesDuringAHoldAndCheckModeIgnoresHolds) {
  Fw fw;
  fw.send("G4P1\n");
  EXPECT_EQ(count(fw.run_for(0.5), "ok"), 0);
  fw.send("!");
  EXPECT_EQ(fw.c.stats().state, "Hold:0");  // grbl dwells at rest: the hold is complete at once
  EXPECT_EQ(count(fw.run_for(5), "ok"), 0);
  fw.send("~");
  EXPECT_EQ(count(fw.run_for(0.49), "ok"), 0);
  EXPECT_EQ(count(fw.run_for(0.02), "ok"), 1);
  fw.send("$C\n");
  fw.send("!");
  EXPECT_EQ(fw.c.stats().state, "Check");
}

TEST(SimGrblController, PerAxisLimitsTimeTheMoveAndShowInSettings) {
  GrblControllerOptions o;
  o.accel_mm_per_s2 = 1e7;  // stiff: the move is all cruise
  o.axis_max_rate_mm_per_min = {0, 0, 600};
  o.axis_accel_mm_per_s2 = {0, 0, 1e6};
  Fw fw(o);
  std::string settings = fw.send("$$\n");
  EXPECT_NE(settings.find("$110=5000.000"), std::string::npos) << settings;
  EXPECT_NE(settings.find("$112=600.000"), std::string::npos);
  EXPECT_NE(settings.find("$122=1000000.000"), std::string::npos);
  fw.send("G0Z-10\n");  // 10 mm at Z's 10 mm/s
  fw.run_for(0.99);
  EXPECT_EQ(fw.c.stats().state, "Run");
  fw.run_for(0.02);
  EXPECT_EQ(fw.c.stats().state, "Idle");
}

TEST(SimGrblController, DwellAnswersOnlyAfterMotionEnds) {
  Fw fw;
  std::string out = fw.send("G1X10F600\nG4P0.01\n");
  EXPECT_EQ(count(out, "ok"), 1);
  out = fw.run_for(3);
  EXPECT_EQ(count(out, "ok"), 1);
}

TEST(SimGrblController, AlarmLocksUntilUnlock) {
  GrblControllerOptions o;
  o.alarm_at_power_on = true;
  GrblController c(o);
  c.power_on(0);
  EXPECT_NE(c.take_output().find("'$X' to unlock"), std::string::npos);
  for (char b : std::string("G0X1\n$X\nG0X1\n")) c.receive(b, 0);
  c.advance(0);
  EXPECT_EQ(c.take_output(), "error:9\r\n[MSG:Caution: Unlocked]\r\nok\r\nok\r\n");
}

TEST(SimGrblController, CheckModeParsesWithoutMovingAndLeavesWithAReset) {
  GrblControllerOptions o;
  o.speed = 0;
  Fw fw(o);
  EXPECT_EQ(fw.send("$C\n"), "[MSG:Enabled]\r\nok\r\n");
  EXPECT_EQ(fw.send("G1X5F100\nG1X5\nG7\n"), "ok\r\nok\r\n" + grbl_error_for("G7") + "\r\n");
  EXPECT_TRUE(fw.c.executed_lines().empty());
  std::string out = fw.send("$C\n");
  EXPECT_EQ(out.substr(0, 22), "[MSG:Disabled]\r\nok\r\n\r\n");
  EXPECT_NE(out.find("Grbl 1.1h"), std::string::npos);
}

TEST(SimGrblController, SoftResetWhileMovingRaisesAlarm3) {
  Fw fw;
  fw.send("G1X100F600\n", 0.2);
  std::string out = fw.send(std::string(1, '\x18'));
  EXPECT_NE(out.find("ALARM:3"), std::string::npos);
  EXPECT_NE(out.find("Grbl 1.1h"), std::string::npos);
  EXPECT_EQ(fw.c.stats().state, "Alarm");
}

TEST(SimGrblController, FaultsAtLineK) {
  GrblControllerOptions o;
  o.speed = 0;
  GrblFaults f;
  f.errors = {{2, 33}};
  f.garble_lines = {3};
  Fw fw(o, f);
  EXPECT_EQ(fw.send("G0X1\nG0X2\nG0X3\n"), "ok\r\nerror:33\r\no#k\r\n");
  GrblFaults silent;
  silent.stop_answering_at_line = 2;
  Fw quiet(o, silent);
  EXPECT_EQ(quiet.send("G0X1\nG0X2\nG0X3\n"), "ok\r\n");
  EXPECT_EQ(quiet.send("?"), "");  // not even status reports
  EXPECT_TRUE(quiet.c.silent());
}

TEST(SimGrblController, TimedAlarmAndSlowConsumption) {
  GrblControllerOptions o;
  o.speed = 0;
  GrblFaults f;
  f.alarm_at_s = 2.0;
  f.alarm_code = 2;
  f.slow_ms_per_line = 100;
  Fw fw(o, f);
  std::string out = fw.send("G0X1\nG0X2\nG0X3\n");
  EXPECT_EQ(count(out, "ok"), 1);  // one line per 100 ms
  out = fw.run_for(0.1);
  EXPECT_EQ(count(out, "ok"), 1);
  out = fw.run_for(0.1);
  EXPECT_EQ(count(out, "ok"), 1);
  EXPECT_DOUBLE_EQ(fw.c.next_event_s(), 2.0);  // the timed alarm is the next thing to happen
  out = fw.run_for(1.9);
  EXPECT_EQ(out, "ALARM:2\r\n");
  EXPECT_EQ(fw.send("G0X4\n"), "error:9\r\n");
}

TEST(SimGrblFaults, SpecsParseAndBadOnesAreNamed) {
  GrblFaults f;
  ASSERT_TRUE(apply_fault_spec("error@120:22", f));
  EXPECT_EQ(f.errors, (std::vector<LineErrorFault>{{120, 22}}));
  ASSERT_TRUE(apply_fault_spec("alarm-at-s@1.5:2", f));
  EXPECT_DOUBLE_EQ(f.alarm_at_s, 1.5);
  ASSERT_TRUE(apply_fault_spec("split", f));
  EXPECT_TRUE(f.split_replies);
  auto bad = apply_fault_spec("explode@3", f);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(bad.error().message.find("explode"), std::string::npos);
  EXPECT_FALSE(apply_fault_spec("error@-1", f));
}

}  // namespace
}  // namespace basso::sim

namespace basso::sim {
namespace {

// Issue 18 item 6: "error@2000:20,error@2001:20" kept only the last error.
TEST(SimGrblFaults, ErrorFaultListErrorsOnEveryListedLine) {
  GrblFaults f;
  for (const char* spec : {"error@2:20", "error@3:22", "garble@4", "garble@5"})
    ASSERT_TRUE(apply_fault_spec(spec, f)) << spec;
  GrblControllerOptions o;
  o.speed = 0;
  Fw fw(o, f);
  EXPECT_EQ(fw.send("G0X1\nG0X2\nG0X3\nG0X4\nG0X5\nG0X6\n"),
            "ok\r\nerror:20\r\nerror:22\r\no#k\r\no#k\r\nok\r\n");
  // A once-only fault given twice is refused rather than silently replaced.
  auto twice = apply_fault_spec("alarm@9", f);
  ASSERT_TRUE(twice);
  twice = apply_fault_spec("alarm@10", f);
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("given twice"), std::string::npos) << twice.error().message;
}

}  // namespace
}  // namespace basso::sim
