// The GRBL streamer on real links: a real pty (opened through the serial-port transport) and
// loopback TCP, against the simulated controller in its own thread.
#include <gtest/gtest.h>

#include <cstdio>

#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/stream_session.h"
#include "basso/protocol/tcp_stream.h"
#include "basso/sim/grbl_simulator.h"

namespace basso::protocol {
namespace {

using namespace std::chrono_literals;
using sim::GrblSimulator;
using sim::GrblSimulatorOptions;
using sim::SimLink;

// A program of `n` short feed moves, 16–24 bytes per line, with comments the streamer strips.
StreamProgram zigzag_program(int n) {
  std::string text = "(zigzag test program)\nG21 G90\nG1 F3000\n";
  for (int i = 0; i < n - 2; ++i) {
    char line[64];
    std::snprintf(line, sizeof line, "G1 X%.3f Y%.3f ; move %d\n", (i % 200) * 0.25, (i % 7) * 1.5,
                  i);
    text += line;
  }
  return *prepare_program(text, "zigzag.nc");
}

std::unique_ptr<ByteStream> connect(const GrblSimulator& sim, SimLink link,
                                    unsigned baud = 115200) {
  if (link == SimLink::pty) {
    auto s = open_serial_port(sim.endpoint(), {.baud = baud});
    EXPECT_TRUE(s) << s.error().to_string();
    return s ? std::move(*s) : nullptr;
  }
  auto s = connect_tcp(*parse_host_port(sim.endpoint()));
  EXPECT_TRUE(s) << s.error().to_string();
  return s ? std::move(*s) : nullptr;
}

std::vector<std::string> texts(const StreamProgram& p) {
  std::vector<std::string> out;
  for (const auto& l : p.lines) out.push_back(l.text);
  return out;
}

GrblSimulatorOptions fast_sim(SimLink link, unsigned baud) {
  GrblSimulatorOptions o;
  o.link = link;
  o.baud = baud;
  o.controller.speed = 0;  // instant machine: the link is the only limit
  return o;
}

TEST(GrblStreamIntegration, TwentyThousandLinesOverAPtyExactlyOnceInOrder) {
  GrblSimulator sim(fast_sim(SimLink::pty, 2'000'000));  // 200 kB/s emulated wire
  ASSERT_TRUE(sim.start());
  auto program = zigzag_program(20000);
  auto expected = texts(program);
  expected.push_back("G4P0.01");  // the end-of-job sync
  GrblStreamSession session(connect(sim, SimLink::pty, 2'000'000), grbl::Streamer(program));
  auto p = session.wait(60s);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  EXPECT_EQ(p.lines_acked, 20000u);
  auto stats = sim.stats();
  EXPECT_EQ(stats.controller.rx_overflow_bytes, 0u);
  EXPECT_EQ(sim.executed_lines(), expected);
  double utilisation = static_cast<double>(p.bytes_sent) / (p.streaming_seconds * 200'000.0);
  RecordProperty("link_utilisation_percent", std::to_string(100 * utilisation));
  std::printf("20,000 lines, %llu bytes in %.2f s over the pty at 2 Mbaud: %.1f %% of the link\n",
              static_cast<unsigned long long>(p.bytes_sent), p.streaming_seconds,
              100 * utilisation);
  EXPECT_GT(utilisation, 0.0);
  EXPECT_LE(utilisation, 1.02);  // cannot beat the emulated wire (2 % for timer granularity)
}

TEST(GrblStreamIntegration, LoopbackTcpExactlyOnceInOrder) {
  GrblSimulator sim(fast_sim(SimLink::tcp, 0));
  ASSERT_TRUE(sim.start());
  auto program = zigzag_program(3000);
  GrblStreamSession session(connect(sim, SimLink::tcp), grbl::Streamer(program));
  auto p = session.wait(60s);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  auto executed = sim.executed_lines();
  ASSERT_EQ(executed.size(), program.lines.size() + 1);
  executed.pop_back();
  EXPECT_EQ(executed, texts(program));
  EXPECT_EQ(sim.stats().controller.rx_overflow_bytes, 0u);
}

TEST(GrblStreamIntegration, ErrorAtLineKStopsWithinTheRxBufferAndNamesLineK) {
  auto o = fast_sim(SimLink::pty, 115200);
  o.faults.errors = {{700, 22}};
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  auto program = zigzag_program(2000);
  GrblStreamSession session(connect(sim, SimLink::pty), grbl::Streamer(program));
  StreamProgress p;
  for (int i = 0; i < 400 && (p = session.progress()).state != StreamState::paused_error; ++i)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(p.state, StreamState::paused_error);
  ASSERT_TRUE(p.fault);
  const auto& line_k = program.lines[699];
  EXPECT_EQ(p.fault->program_line, line_k.source_line);
  EXPECT_EQ(p.fault->line_text, line_k.text);
  EXPECT_EQ(p.fault->controller_code, 22);
  std::this_thread::sleep_for(300ms);  // never resumes on its own, sends nothing more
  EXPECT_EQ(session.progress().state, StreamState::paused_error);
  auto executed = sim.executed_lines();
  ASSERT_GE(executed.size(), 699u);
  std::size_t after_k = executed.size() - 699;
  std::size_t shortest = 128;
  for (const auto& l : program.lines) shortest = std::min(shortest, l.text.size() + 1);
  EXPECT_LE(after_k, 128 / shortest) << after_k << " lines after line k were executed";
  EXPECT_EQ(executed[698], program.lines[698].text);
  ASSERT_TRUE(session.abort());
  EXPECT_EQ(session.wait(5s).state, StreamState::aborted);
}

TEST(GrblStreamIntegration, AlarmFailsTheJob) {
  auto o = fast_sim(SimLink::tcp, 0);
  o.faults.alarm_at_line = 100;
  o.faults.alarm_code = 2;
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  GrblStreamSession session(connect(sim, SimLink::tcp), grbl::Streamer(zigzag_program(500)));
  auto p = session.wait(20s);
  ASSERT_EQ(p.state, StreamState::failed);
  EXPECT_EQ(p.fault->error.code, ErrorCode::controller_alarm);
  EXPECT_NE(p.fault->error.message.find("possibly lost"), std::string::npos);
  EXPECT_LT(p.last_acked_source_line, 500u);
}

TEST(GrblStreamIntegration, ResetBannerMidJobFails) {
  auto o = fast_sim(SimLink::pty, 0);
  o.faults.reset_at_line = 50;
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  GrblStreamSession session(connect(sim, SimLink::pty), grbl::Streamer(zigzag_program(500)));
  auto p = session.wait(20s);
  ASSERT_EQ(p.state, StreamState::failed);
  EXPECT_NE(p.fault->error.message.find("reset"), std::string::npos);
}

TEST(GrblStreamIntegration, DisconnectInterruptsWithLastAckedLine) {
  for (SimLink link : {SimLink::tcp, SimLink::pty}) {
    auto o = fast_sim(link, 0);
    o.faults.disconnect_at_line = 300;
    GrblSimulator sim(o);
    ASSERT_TRUE(sim.start());
    auto program = zigzag_program(1000);
    GrblStreamSession session(connect(sim, link), grbl::Streamer(program));
    auto p = session.wait(20s);
    ASSERT_EQ(p.state, StreamState::interrupted);
    EXPECT_EQ(p.fault->error.code, ErrorCode::connection_lost);
    // Line 299 was the last the controller took; oks still in flight when the link dropped are
    // lost with it (a pty hang-up and a TCP reset discard them), so the streamer's record may
    // trail by what was in flight — never lead.
    EXPECT_EQ(sim.executed_lines().size(), 299u);
    EXPECT_LE(p.last_acked_source_line, program.lines[298].source_line);
    EXPECT_GE(p.lines_acked, 299u - 128u / 16u);
    EXPECT_NE(p.fault->error.message.find("last acknowledged: line"), std::string::npos);
  }
}

TEST(GrblStreamIntegration, SilentControllerTimesOutInsteadOfHanging) {
  auto o = fast_sim(SimLink::pty, 115200);
  o.faults.stop_answering_at_line = 40;
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  grbl::StreamerOptions so;
  so.reply_timeout = 800ms;
  GrblStreamSession session(connect(sim, SimLink::pty), grbl::Streamer(zigzag_program(500), so));
  auto p = session.wait(20s);
  ASSERT_EQ(p.state, StreamState::interrupted);
  EXPECT_EQ(p.fault->error.code, ErrorCode::timeout);
  EXPECT_EQ(p.last_acked_source_line, zigzag_program(500).lines[38].source_line);
}

TEST(GrblStreamIntegration, SplitRepliesStillCountCorrectly) {
  auto o = fast_sim(SimLink::tcp, 0);
  o.faults.split_replies = true;
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  auto program = zigzag_program(300);
  GrblStreamSession session(connect(sim, SimLink::tcp), grbl::Streamer(program));
  auto p = session.wait(30s);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  EXPECT_EQ(sim.executed_lines().size(), 301u);
}

TEST(GrblStreamIntegration, CheckModeValidatesWithoutMoving) {
  GrblSimulator sim(fast_sim(SimLink::tcp, 0));
  ASSERT_TRUE(sim.start());
  grbl::StreamerOptions so;
  so.check_mode = true;
  GrblStreamSession session(connect(sim, SimLink::tcp), grbl::Streamer(zigzag_program(200), so));
  auto p = session.wait(20s);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  EXPECT_EQ(p.lines_acked, 200u);
  EXPECT_TRUE(sim.executed_lines().empty());
}

TEST(GrblStreamIntegration, HoldAndResumeWithARealMachineSpeed) {
  auto o = fast_sim(SimLink::tcp, 0);
  o.controller.speed = 50;  // fast, but motion takes time
  GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  auto program = zigzag_program(400);
  GrblStreamSession session(connect(sim, SimLink::tcp), grbl::Streamer(program));
  while (session.progress().state != StreamState::streaming) std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(session.hold());
  std::this_thread::sleep_for(100ms);
  auto held = session.progress();
  EXPECT_EQ(held.state, StreamState::holding);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(session.progress().lines_sent, held.lines_sent);  // nothing sent while holding
  ASSERT_TRUE(session.resume());
  auto p = session.wait(60s);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  EXPECT_EQ(sim.executed_lines().size(), 401u);
}

}  // namespace
}  // namespace basso::protocol
