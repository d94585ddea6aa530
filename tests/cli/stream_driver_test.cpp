// The `basso stream` driver loop (cli/src/stream_driver.h) on a real Modbus session against the
// Modbus simulator over loopback TCP.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <string>
#include <thread>

#include "basso/protocol/modbus_master.h"
#include "basso/protocol/modbus_stream_session.h"
#include "basso/protocol/stream_program.h"
#include "basso/sim/modbus_simulator.h"
#include "stream_driver.h"

namespace basso::cli {
namespace {

using namespace std::chrono_literals;
namespace mb = protocol::modbus;

// Regression: a job the controller paused before drive_stream's first look (the simulator at
// speed 0 rejects a line within a few transactions) kept `shown` at paused_error, so the policy
// never ran and the job waited forever for an operator who was not there: StreamCli.
// ModbusControllerErrorStopsTheJob hung in 2 of 300 runs on a loaded machine.
TEST(DriveStream, RegressionAJobPausedBeforeTheDriverStartsGetsThePolicy) {
  sim::ModbusSimulator controller(
      {.tcp_port = 0, .speed_factor = 0, .faults = {.error_at_line = 3, .error_code = 3}});
  ASSERT_TRUE(controller.start());
  std::string text = "G21 G90\n";
  for (int i = 0; i < 40; ++i) text += "G1 X" + std::to_string(i) + " F600\n";
  auto program = protocol::prepare_program(text, "prog.nc", mb::kSlotPayloadChars + 1);
  ASSERT_TRUE(program) << program.error().to_string();
  mb::ModbusMasterOptions options;
  auto endpoint =
      mb::parse_modbus_tcp_endpoint("127.0.0.1:" + std::to_string(controller.tcp_port()), 1);
  ASSERT_TRUE(endpoint) << endpoint.error().to_string();
  options.endpoint = *endpoint;
  mb::ModbusStreamSession session(options, std::move(*program));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (session.progress().state != protocol::StreamState::paused_error &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(2ms);
  ASSERT_EQ(session.progress().state, protocol::StreamState::paused_error);

  ProgressBar bar(false, 0ms);
  auto driven =
      std::async(std::launch::async, [&] { return drive_stream(session, bar, OnError::abort); });
  if (driven.wait_for(10s) == std::future_status::timeout) {
    ADD_FAILURE() << "drive_stream left the paused job waiting";
    (void)session.abort();  // unstick it
  }
  const DriveResult r = driven.get();
  EXPECT_EQ(r.progress.state, protocol::StreamState::aborted);
  ASSERT_TRUE(r.aborted_on);
  EXPECT_EQ(r.aborted_on->program_line, 3u);  // the third line executed
  EXPECT_EQ(r.paused_on_errors, 1u);
}

}  // namespace
}  // namespace basso::cli
