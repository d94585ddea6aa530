// ModbusStreamSession, the Modbus StreamJob, against the simulated controller over real loopback
// TCP: driven only through the StreamJob interface (as `basso stream` and the daemon drive it), a
// job runs to the end line for line; a rejected line waits in paused_error until resume()
// continues with the next line; hold/resume keep every line; abort resets the controller; a dead
// port ends interrupted with the reason.
#include <gtest/gtest.h>

#include <string>

#include "basso/protocol/modbus_stream_session.h"
#include "basso/sim/modbus_simulator.h"

namespace basso {
namespace {

using protocol::StreamJob;
using protocol::StreamProgram;
using protocol::StreamProgress;
using protocol::StreamState;
using namespace protocol::modbus;
using namespace std::chrono_literals;

StreamProgram zigzag(int lines) {
  std::string text = "G21 G90 F5000\n";
  for (int i = 1; i < lines; ++i)
    text += "G1 X" + std::to_string(2 * (i % 2)) + " Y" + std::to_string(i) + "\n";
  auto program = protocol::prepare_program(text, "zigzag.nc", kSlotPayloadChars + 1);
  EXPECT_TRUE(program.has_value());
  return *program;
}

std::vector<std::string> texts(const StreamProgram& program) {
  std::vector<std::string> out;
  for (const auto& line : program.lines) out.push_back(line.text);
  return out;
}

struct Controller {
  explicit Controller(double speed = 0, sim::ModbusFaults faults = {}) {
    sim::ModbusSimulatorOptions options;
    options.tcp_port = 0;
    options.speed_factor = speed;
    options.faults = faults;
    simulator = std::make_unique<sim::ModbusSimulator>(options);
    EXPECT_TRUE(simulator->start().has_value());
  }
  ModbusMasterOptions master() const {
    ModbusMasterOptions o;
    o.endpoint = *parse_modbus_tcp_endpoint("127.0.0.1:" + std::to_string(simulator->tcp_port()));
    o.response_timeout = 30ms;
    o.backoff_max = 8ms;
    return o;
  }
  std::unique_ptr<sim::ModbusSimulator> simulator;
};

// Waits (bounded) until `job` reports `state` or ends; the last snapshot.
StreamProgress wait_for(StreamJob& job, StreamState state) {
  StreamProgress p = job.progress();
  for (int i = 0; i < 400 && p.state != state && !is_terminal(p.state); ++i) p = job.wait(25ms);
  return p;
}

TEST(ModbusStreamSession, StreamsEveryLineThroughTheStreamJobInterface) {
  Controller c;
  const StreamProgram program = zigzag(200);
  ModbusStreamSession session(c.master(), program);
  StreamJob& job = session;
  EXPECT_EQ(job.link_description(), c.master().endpoint.describe());
  const StreamProgress p = wait_for(job, StreamState::done);
  ASSERT_EQ(p.state, StreamState::done) << (p.fault ? p.fault->error.to_string() : "");
  EXPECT_EQ(p.lines_acked, program.lines.size());
  EXPECT_EQ(c.simulator->executed_lines(), texts(program));
  ASSERT_TRUE(session.report());
  EXPECT_EQ(session.report()->lines_executed, program.lines.size());
  ASSERT_TRUE(session.last_status());
  EXPECT_EQ(session.last_status()->position_um[1], 199'000);
  EXPECT_EQ(job.hold().error().code, ErrorCode::conflict);  // final: nothing more to steer
  EXPECT_EQ(job.send_realtime('\x91').error().code, ErrorCode::unsupported);
}

TEST(ModbusStreamSession, ARejectedLineWaitsUntilResumeContinuesWithTheNextLine) {
  sim::ModbusFaults faults;
  faults.error_at_line = 5;
  Controller c(0, faults);
  const StreamProgram program = zigzag(40);
  ModbusStreamSession session(c.master(), program);
  StreamProgress p = wait_for(session, StreamState::paused_error);
  ASSERT_EQ(p.state, StreamState::paused_error);
  ASSERT_TRUE(p.fault);
  EXPECT_EQ(p.fault->program_line, 5u);
  // It stays there: nothing continues on its own.
  p = session.wait(200ms);
  EXPECT_EQ(p.state, StreamState::paused_error);
  EXPECT_EQ(c.simulator->executed_lines().size(), 4u);
  ASSERT_TRUE(session.resume());
  p = wait_for(session, StreamState::done);
  ASSERT_EQ(p.state, StreamState::done);
  auto expected = texts(program);
  expected.erase(expected.begin() + 4);
  EXPECT_EQ(c.simulator->executed_lines(), expected);
}

TEST(ModbusStreamSession, HoldAndResumeKeepEveryLine) {
  Controller c(20);  // 2 mm moves at 5000 mm/min: ~1.5 ms each at 20x
  const StreamProgram program = zigzag(150);
  ModbusStreamSession session(c.master(), program);
  StreamProgress p = session.progress();
  for (int i = 0; i < 400 && p.lines_acked < 30 && !is_terminal(p.state); ++i)
    p = session.wait(5ms);
  ASSERT_TRUE(session.hold());
  p = wait_for(session, StreamState::holding);
  EXPECT_EQ(p.state, StreamState::holding);
  ASSERT_TRUE(session.resume());
  p = wait_for(session, StreamState::done);
  ASSERT_EQ(p.state, StreamState::done);
  EXPECT_EQ(c.simulator->executed_lines(), texts(program));
}

TEST(ModbusStreamSession, AbortResetsTheController) {
  Controller c(5);
  ModbusStreamSession session(c.master(), zigzag(400));
  StreamProgress p = session.progress();
  for (int i = 0; i < 400 && p.lines_acked < 20 && !is_terminal(p.state); ++i)
    p = session.wait(5ms);
  ASSERT_TRUE(session.abort());
  p = wait_for(session, StreamState::aborted);
  EXPECT_EQ(p.state, StreamState::aborted);
  EXPECT_EQ(c.simulator->status().reset_count, 1);
  EXPECT_LT(c.simulator->executed_lines().size(), 400u);
}

TEST(ModbusStreamSession, NothingListeningEndsInterruptedWithTheReason) {
  Controller c;
  auto options = c.master();
  c.simulator->stop();
  options.max_attempts = 2;
  ModbusStreamSession session(options, zigzag(10));
  const StreamProgress p = wait_for(session, StreamState::interrupted);
  EXPECT_EQ(p.state, StreamState::interrupted);
  ASSERT_TRUE(p.fault);
  EXPECT_EQ(p.fault->error.code, ErrorCode::connection_lost);
}

}  // namespace
}  // namespace basso
