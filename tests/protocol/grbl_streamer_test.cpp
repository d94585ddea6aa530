// Byte-level tests of the GRBL streamer state machine: no I/O, a ManualClock, replies fed as
// the exact bytes a GRBL 1.1 controller sends.
#include "basso/protocol/grbl_streamer.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace basso::protocol::grbl {
namespace {

using namespace std::chrono_literals;

constexpr std::string_view kBanner = "\r\nGrbl 1.1h ['$' for help]\r\n";
constexpr std::string_view kInfo = "[VER:1.1h.20190830:]\r\n[OPT:V,15,128]\r\nok\r\n";
constexpr std::string_view kIdle = "<Idle|MPos:0.000,0.000,0.000|FS:0,0>\r\n";

StreamProgram program_of(std::vector<std::string> lines) {
  std::string text;
  for (auto& l : lines) text += l + "\n";
  return *prepare_program(text, "test.nc");
}

// n lines "G1X<i>F1000" padded with zeros to exactly `bytes` bytes on the wire.
StreamProgram fixed_lines(int n, std::size_t bytes) {
  std::vector<std::string> lines;
  for (int i = 0; i < n; ++i) {
    lines.push_back("G1F1000X" + std::to_string(i) + ".");
    while (lines.back().size() < bytes - 1) lines.back() += "0";
  }
  return program_of(lines);
}

std::size_t count_lines(std::string_view out) { return std::count(out.begin(), out.end(), '\n'); }

struct Harness {
  ManualClock clock;
  Streamer streamer;
  explicit Harness(StreamProgram p, StreamerOptions o = {}) : streamer(std::move(p), o) {
    streamer.on_open(clock.now());
  }
  std::string feed(std::string_view bytes) {
    streamer.on_bytes(bytes, clock.now());
    return streamer.take_output();
  }
  std::string tick(Clock::duration d) {
    clock.advance(d);
    streamer.tick(clock.now());
    return streamer.take_output();
  }
  // Banner, $I, Idle: returns the first burst of job lines.
  std::string start() {
    EXPECT_EQ(feed(kBanner), "$I\n");
    EXPECT_EQ(feed(kInfo), "?");
    return feed(kIdle);
  }
};

TEST(GrblStreamer, HandshakeThenFillsExactlyTheRxBuffer) {
  Harness h(fixed_lines(20, 20));
  std::string burst = h.start();
  EXPECT_EQ(h.streamer.state(), StreamState::streaming);
  EXPECT_EQ(burst.size(), 120u);  // 6 × 20 bytes ≤ 128; a 7th would make 140
  EXPECT_EQ(count_lines(burst), 6u);
  EXPECT_EQ(h.streamer.buffer_sizes().rx_buffer_bytes, 128);
}

TEST(GrblStreamer, RxSizeComesFromOpt) {
  Harness h(fixed_lines(40, 20));
  h.feed(kBanner);
  h.feed("[VER:1.1h.20190830:]\r\n[OPT:V,35,254]\r\nok\r\n");
  std::string burst = h.feed(kIdle);
  EXPECT_EQ(count_lines(burst), 12u);  // 240 ≤ 254
}

TEST(GrblStreamer, SplitOkCountsOnlyWhenTheLineIsComplete) {
  Harness h(fixed_lines(20, 20));
  h.start();
  EXPECT_EQ(h.feed("o"), "");
  EXPECT_EQ(h.feed("k"), "");
  EXPECT_EQ(h.feed("\r"), "");
  std::string next = h.feed("\n");
  EXPECT_EQ(count_lines(next), 1u);
  EXPECT_EQ(h.streamer.progress(h.clock.now()).lines_acked, 1u);
}

TEST(GrblStreamer, StatusReportsAndPushMessagesAreNeverCounted) {
  Harness h(fixed_lines(20, 20));
  h.start();
  std::string out = h.feed(
      "<Run|MPos:1.000,0.000,0.000|Bf:10,100|FS:1000,0>\r\n[MSG:Pgm End]\r\n"
      "<Run|MPos:1.0");
  EXPECT_EQ(out, "");
  EXPECT_EQ(h.streamer.progress(h.clock.now()).lines_acked, 0u);
  out = h.feed(
      "00,0.000,0.000|FS:1000,0>\r\nok\r\n[GC:G1 G54 G17 G21 G90 G94 M5 M9 T0 F1000 S0]\r\nok\r\n");
  EXPECT_EQ(count_lines(out), 2u);
  EXPECT_EQ(h.streamer.progress(h.clock.now()).lines_acked, 2u);
  EXPECT_EQ(h.streamer.last_status()->state, MachineState::run);
}

TEST(GrblStreamer, DollarCommandsGoSendAndWait) {
  Harness h(program_of({"G1X1F100", "$10=0", "G1X2", "G1X3"}));
  std::string burst = h.start();
  EXPECT_EQ(burst, "G1X1F100\n");  // $10=0 waits for an empty queue
  EXPECT_EQ(h.feed("ok\r\n"), "$10=0\n");
  EXPECT_EQ(h.feed("ok\r\n"), "G1X2\nG1X3\n");  // nothing followed $10=0 before its ok
}

TEST(GrblStreamer, EepromGcodeAlsoWaits) {
  EXPECT_TRUE(needs_send_and_wait("G10L20P1X0"));
  EXPECT_TRUE(needs_send_and_wait("G28.1"));
  EXPECT_FALSE(needs_send_and_wait("G100"));
  EXPECT_FALSE(needs_send_and_wait("$J=G91X1F100"));
  EXPECT_TRUE(needs_send_and_wait("$X"));
}

TEST(GrblStreamer, ErrorFeedHoldsStopsAndNamesTheLine) {
  Harness h(program_of({"G0X0", "(comment)", "G1X1F100", "G5X1", "G1X3", "G1X4"}));
  h.start();
  std::string out = h.feed("ok\r\nok\r\nerror:20\r\n");
  EXPECT_EQ(out, "!");
  EXPECT_EQ(h.streamer.state(), StreamState::paused_error);
  auto p = h.streamer.progress(h.clock.now());
  ASSERT_TRUE(p.fault);
  EXPECT_EQ(p.fault->program_line, 4u);  // source line number, comments counted
  EXPECT_EQ(p.fault->line_text, "G5X1");
  EXPECT_EQ(p.fault->controller_code, 20);
  EXPECT_EQ(p.fault->error.code, ErrorCode::controller_error);
  EXPECT_NE(p.fault->error.message.find("invalid G-code command"), std::string::npos)
      << p.fault->error.message;
  // Lines already in flight still get answers; nothing new is sent; no resume on its own.
  EXPECT_EQ(h.feed("ok\r\nok\r\n"), "");
  EXPECT_EQ(h.tick(1s).find('\n'), std::string::npos);
  EXPECT_EQ(h.streamer.state(), StreamState::paused_error);
  ASSERT_TRUE(h.streamer.resume(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "G4P0.01\n");   // all lines done: sync (the poll is out)
  EXPECT_EQ(h.feed("<Hold:0|MPos:1,0,0>\r\n"), "~");  // the cycle start once the hold is complete
}

TEST(GrblStreamer, ManualCommandOkIsNotCreditedToTheJob) {
  Harness h(program_of({"G1X1F100", "G1X2"}));
  h.start();
  ASSERT_TRUE(h.streamer.send_command("g0 z5", h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "G0Z5\n");
  h.feed("ok\r\n");  // answers G1X1F100
  EXPECT_EQ(h.streamer.progress(h.clock.now()).lines_acked, 1u);
  h.feed("ok\r\n");  // answers G1X2
  EXPECT_EQ(h.streamer.progress(h.clock.now()).lines_acked, 2u);
  EXPECT_TRUE(h.streamer.take_manual_replies().empty());
  h.feed("error:2\r\n");  // answers G0Z5: the job is not paused by it
  auto replies = h.streamer.take_manual_replies();
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_FALSE(replies[0].ok);
  EXPECT_EQ(replies[0].error_code, 2);
  EXPECT_EQ(h.streamer.state(), StreamState::finishing);
}

TEST(GrblStreamer, EndsWithSyncAndIdle) {
  Harness h(program_of({"G1X1F100"}));
  h.start();
  EXPECT_EQ(h.feed("ok\r\n"), "G4P0.01\n");
  EXPECT_EQ(h.streamer.state(), StreamState::finishing);
  EXPECT_EQ(h.feed("ok\r\n"), "?");
  h.feed("<Run|MPos:0,0,0>\r\n");
  EXPECT_EQ(h.streamer.state(), StreamState::finishing);
  h.tick(300ms);
  h.feed(kIdle);
  EXPECT_EQ(h.streamer.state(), StreamState::done);
  EXPECT_DOUBLE_EQ(h.streamer.progress(h.clock.now()).percent, 100);
}

TEST(GrblStreamer, AlarmFailsAndSaysPositionIsLost) {
  Harness h(fixed_lines(10, 20));
  h.start();
  h.feed("ok\r\nALARM:1\r\n");
  EXPECT_EQ(h.streamer.state(), StreamState::failed);
  auto p = h.streamer.progress(h.clock.now());
  EXPECT_EQ(p.fault->error.code, ErrorCode::controller_alarm);
  EXPECT_NE(p.fault->error.message.find("possibly lost"), std::string::npos);
  EXPECT_NE(p.fault->error.message.find("Hard limit"), std::string::npos) << p.fault->error.message;
  EXPECT_EQ(p.last_acked_source_line, 1u);
  EXPECT_EQ(h.feed("ok\r\n"), "");  // final: nothing more is sent
}

TEST(GrblStreamer, BannerMidJobMeansResetAndFails) {
  Harness h(fixed_lines(10, 20));
  h.start();
  h.feed("ok\r\n");
  h.feed(kBanner);
  EXPECT_EQ(h.streamer.state(), StreamState::failed);
  EXPECT_NE(h.streamer.progress(h.clock.now()).fault->error.message.find("reset"),
            std::string::npos);
}

TEST(GrblStreamer, DisconnectInterruptsWithLastAckedLine) {
  Harness h(fixed_lines(10, 20));
  h.start();
  h.feed("ok\r\nok\r\n");
  h.streamer.on_disconnected(Error{ErrorCode::connection_lost, "EOF"}, h.clock.now());
  EXPECT_EQ(h.streamer.state(), StreamState::interrupted);
  auto p = h.streamer.progress(h.clock.now());
  EXPECT_EQ(p.last_acked_source_line, 2u);
  EXPECT_EQ(p.fault->error.code, ErrorCode::connection_lost);
  EXPECT_NE(p.fault->error.message.find("line 2"), std::string::npos);
}

TEST(GrblStreamer, SilentControllerTimesOutNotHangs) {
  StreamerOptions o;
  o.reply_timeout = 2s;
  Harness h(fixed_lines(10, 20), o);
  h.start();
  std::string out;
  for (int i = 0; i < 9; ++i) out += h.tick(200ms);  // polls go out, nothing answers
  EXPECT_EQ(h.streamer.state(), StreamState::streaming);
  out = h.tick(300ms);
  EXPECT_EQ(h.streamer.state(), StreamState::interrupted);
  EXPECT_EQ(out, "!");
  EXPECT_EQ(h.streamer.progress(h.clock.now()).fault->error.code, ErrorCode::timeout);
}

TEST(GrblStreamer, PollsAtMostFiveTimesASecond) {
  Harness h(fixed_lines(3, 20));
  h.start();
  std::string out;
  for (int i = 0; i < 100; ++i) {
    out += h.tick(10ms);
    h.feed("<Run|MPos:0,0,0>\r\n");
  }
  EXPECT_EQ(std::count(out.begin(), out.end(), '?'), 5);  // 1 s
}

TEST(GrblStreamer, NoBannerSendsOneSoftResetThenFails) {
  Harness h(fixed_lines(3, 20));
  EXPECT_EQ(h.tick(2600ms), std::string(1, '\x18'));
  EXPECT_EQ(h.streamer.state(), StreamState::connecting);
  h.tick(2600ms);
  EXPECT_EQ(h.streamer.state(), StreamState::failed);
  EXPECT_EQ(h.streamer.progress(h.clock.now()).fault->error.code, ErrorCode::timeout);
}

TEST(GrblStreamer, SomethingElseAnsweringIsAClearError) {
  Harness h(fixed_lines(3, 20));
  h.feed("start\r\necho:Marlin 2.0\r\n");
  h.tick(2600ms);
  h.tick(2600ms);
  auto p = h.streamer.progress(h.clock.now());
  EXPECT_EQ(p.state, StreamState::failed);
  EXPECT_EQ(p.fault->error.code, ErrorCode::protocol_error);
  EXPECT_NE(p.fault->error.message.find("Marlin"), std::string::npos);
  Harness old(fixed_lines(3, 20));
  old.feed("Grbl 0.9j ['$' for help]\r\n");
  EXPECT_EQ(old.streamer.progress(old.clock.now()).fault->error.code, ErrorCode::unsupported);
}

TEST(GrblStreamer, AlarmStateAtStartRefusesToStream) {
  Harness h(fixed_lines(3, 20));
  h.feed(kBanner);
  h.feed(kInfo);
  EXPECT_EQ(h.feed("<Alarm|MPos:0,0,0>\r\n"), "");
  EXPECT_EQ(h.streamer.state(), StreamState::failed);
  EXPECT_NE(h.streamer.progress(h.clock.now()).fault->error.message.find("$X"), std::string::npos);
}

TEST(GrblStreamer, GarbledReplyStopsSafely) {
  Harness h(fixed_lines(10, 20));
  h.start();
  EXPECT_EQ(h.feed("o#\r\n"), "!");
  EXPECT_EQ(h.streamer.state(), StreamState::failed);
  EXPECT_EQ(h.streamer.progress(h.clock.now()).fault->error.code, ErrorCode::protocol_error);
}

TEST(GrblStreamer, HoldResumeAndAbortWithSoftReset) {
  Harness h(fixed_lines(20, 20));
  h.start();
  ASSERT_TRUE(h.streamer.hold(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "!");
  EXPECT_EQ(h.feed("ok\r\n"), "");  // holding: no new lines
  // No report since the hold: the cycle start waits for one that says Hold:0 (lines resume).
  ASSERT_TRUE(h.streamer.resume(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "?G1F1000X6.000000000\n");
  EXPECT_EQ(h.feed("<Hold:0|MPos:0,0,0>\r\n"), "~");
  ASSERT_TRUE(h.streamer.abort(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "!?");
  EXPECT_EQ(h.feed("<Hold:1|MPos:0,0,0>\r\n"), "");
  EXPECT_EQ(h.feed("<Hold:0|MPos:0,0,0>\r\n"), std::string(1, '\x18'));
  EXPECT_EQ(h.streamer.state(), StreamState::aborted);
  EXPECT_EQ(h.streamer.progress(h.clock.now()).fault->error.code, ErrorCode::cancelled);
  EXPECT_FALSE(h.streamer.resume(h.clock.now()));
}

// GRBL ignores `~` while a feed hold decelerates (Hold:1): the streamer sends it only once a
// report shows the hold complete, at once when one already has, and drops it when the machine
// was resumed otherwise (a pendant's cycle start).
TEST(GrblStreamer, CycleStartWaitsForTheHoldToComplete) {
  Harness h(fixed_lines(20, 20));
  h.start();
  ASSERT_TRUE(h.streamer.hold(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "!");
  EXPECT_EQ(h.feed("<Hold:1|MPos:1,0,0>\r\n"), "");
  ASSERT_TRUE(h.streamer.resume(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "?");            // still decelerating: ask
  EXPECT_EQ(h.feed("<Hold:1|MPos:1.5,0,0>\r\n"), "");  // not yet: the next poll asks again
  EXPECT_EQ(h.tick(std::chrono::milliseconds(250)), "?");
  EXPECT_EQ(h.feed("<Hold:0|MPos:2,0,0>\r\n"), "~");
  EXPECT_EQ(h.streamer.state(), StreamState::streaming);

  // Complete before resume: `~` at once.
  ASSERT_TRUE(h.streamer.hold(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "!");
  h.feed("<Hold:0|MPos:2,0,0>\r\n");
  ASSERT_TRUE(h.streamer.resume(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "~");

  // Resumed from the machine while the request waits: nothing more is sent.
  ASSERT_TRUE(h.streamer.hold(h.clock.now()));
  h.streamer.take_output();
  ASSERT_TRUE(h.streamer.resume(h.clock.now()));
  EXPECT_EQ(h.streamer.take_output(), "?");
  EXPECT_EQ(h.feed("<Run|MPos:2,0,0>\r\n"), "");
  EXPECT_EQ(h.feed("<Hold:0|MPos:2,0,0>\r\n"), "");
}

TEST(GrblStreamer, AbortResetsAfterTimeoutEvenWithoutHoldReport) {
  Harness h(fixed_lines(20, 20));
  h.start();
  ASSERT_TRUE(h.streamer.abort(h.clock.now()));
  h.streamer.take_output();
  EXPECT_EQ(h.tick(1600ms), std::string(1, '\x18'));
  EXPECT_EQ(h.streamer.state(), StreamState::aborted);
}

TEST(GrblStreamer, SendAndWaitMethodKeepsOneLineInFlight) {
  StreamerOptions o;
  o.method = StreamMethod::send_and_wait;
  Harness h(fixed_lines(5, 20), o);
  EXPECT_EQ(count_lines(h.start()), 1u);
  EXPECT_EQ(count_lines(h.feed("ok\r\n")), 1u);
}

TEST(GrblStreamer, CheckModeWrapsTheJobInDollarC) {
  StreamerOptions o;
  o.check_mode = true;
  Harness h(program_of({"G1X1F100"}), o);
  h.feed(kBanner);
  h.feed(kInfo);
  EXPECT_EQ(h.feed(kIdle), "$C\n");
  EXPECT_EQ(h.feed("[MSG:Enabled]\r\nok\r\n"), "G1X1F100\n");
  EXPECT_EQ(h.feed("ok\r\n"), "$C\n");
  h.feed("[MSG:Disabled]\r\nok\r\n");
  EXPECT_EQ(h.streamer.state(), StreamState::finishing);
  h.feed(kBanner);  // leaving check mode soft-resets GRBL: that is the end
  EXPECT_EQ(h.streamer.state(), StreamState::done);
}

TEST(GrblStreamer, CheckModeCollectsEveryErrorWithoutHolding) {
  StreamerOptions o;
  o.check_mode = true;
  Harness h(program_of({"G1X1F100", "G5", "G1X2", "G7"}), o);
  h.feed(kBanner);
  h.feed(kInfo);
  h.feed(kIdle);
  h.feed("[MSG:Enabled]\r\nok\r\n");
  EXPECT_EQ(h.feed("ok\r\nerror:20\r\nok\r\nerror:20\r\n"), "$C\n");  // no '!' in check mode
  h.feed("[MSG:Disabled]\r\nok\r\n");
  h.feed(kBanner);
  auto p = h.streamer.progress(h.clock.now());
  EXPECT_EQ(p.state, StreamState::done);
  ASSERT_EQ(p.controller_errors.size(), 2u);
  EXPECT_EQ(p.controller_errors[0].program_line, 2u);
  EXPECT_EQ(p.controller_errors[1].program_line, 4u);
}

TEST(GrblStreamer, OverridesPassThroughOthersRefused) {
  Harness h(fixed_lines(3, 20));
  h.start();
  ASSERT_TRUE(h.streamer.send_realtime('\x91'));
  ASSERT_TRUE(h.streamer.send_realtime('\x85'));
  EXPECT_EQ(h.streamer.take_output(), "\x91\x85");
  EXPECT_FALSE(h.streamer.send_realtime('A'));
  EXPECT_FALSE(h.streamer.send_command(std::string(90, 'X'), h.clock.now()));
}

TEST(GrblStreamer, ProgressUsesTimeEstimates) {
  auto p = fixed_lines(4, 20);
  for (std::size_t i = 0; i < 4; ++i) p.lines[i].estimated_seconds = i == 0 ? 7.0 : 1.0;
  Harness h(std::move(p));
  h.start();
  h.feed("ok\r\n");
  auto pr = h.streamer.progress(h.clock.now());
  EXPECT_DOUBLE_EQ(pr.percent, 70.0);
  EXPECT_DOUBLE_EQ(*pr.remaining_seconds, 3.0);
  EXPECT_EQ(pr.lines_sent, 4u);
  EXPECT_EQ(pr.bytes_sent, 80u);
}

}  // namespace
}  // namespace basso::protocol::grbl
