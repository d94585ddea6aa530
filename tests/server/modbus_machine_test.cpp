// bassod streaming to Modbus machines: a real libmodbus server (the project's Modbus simulator,
// basso/sim/modbus_simulator.h) on an ephemeral loopback port or a pty, a daemon with a
// modbus-tcp / modbus-rtu machine, real HTTP. The simulator's executed-line record equals the
// program; pause/resume (hold/resume commands), cancel (hold + reset), a rejected line (paused,
// continue = clear_error), an unreachable controller.
#include <fstream>
#include <sstream>
#include <thread>

#include "basso/protocol/modbus_register_map.h"
#include "basso/protocol/stream_program.h"
#include "basso/sim/modbus_simulator.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;
using test::DaemonFixture;

std::vector<protocol::ProgramLine> wire(const std::string& program) {
  auto p = protocol::prepare_program(program, "p.nc", protocol::modbus::kSlotPayloadChars + 1);
  EXPECT_TRUE(p) << p.error().to_string();
  return p ? p->lines : std::vector<protocol::ProgramLine>{};
}

std::vector<std::string> texts(const std::string& program) {
  std::vector<std::string> out;
  for (const auto& l : wire(program)) out.push_back(l.text);
  return out;
}

// `moves` 10 mm feed moves around a square at Z-1: at speed_factor 25 each takes ~20 ms.
std::string long_program(int moves) {
  std::string p = "G21 G90\nM3 S12000\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F600\n";
  const char* corners[] = {"X10 Y0", "X10 Y10", "X0 Y10", "X0 Y0"};
  for (int i = 0; i < moves; ++i) p += std::string("G1 ") + corners[i % 4] + " F1200\n";
  return p + "G0 Z5\nM5\n";
}

class ModbusMachine : public DaemonFixture {
 protected:
  // Starts the simulator (TCP on an ephemeral port, or RTU on a pty), then the daemon with one
  // machine "mb1" pointing at it.
  void start_with(double speed_factor, sim::ModbusFaults faults = {}, bool rtu = false) {
    sim::ModbusSimulatorOptions o;
    o.tcp_port = 0;
    o.speed_factor = speed_factor;
    o.faults = faults;
    o.rtu = rtu;
    o.unit_id = rtu ? 7 : 1;
    simulator = std::make_unique<sim::ModbusSimulator>(o);
    auto started = simulator->start();
    ASSERT_TRUE(started) << started.error().to_string();
    const std::string transport = rtu ? R"({"kind": "modbus-rtu", "device": ")" +
                                            simulator->pty_path() +
                                            R"(", "baud": 115200, "unit_id": 7})"
                                      : R"({"kind": "modbus-tcp", "host": "127.0.0.1", "port": )" +
                                            std::to_string(simulator->tcp_port()) + "}";
    start("", {{"mb1", R"({"name": "mb1", "transport": )" + transport + "}"}});
  }
  void TearDown() override {
    DaemonFixture::TearDown();
    simulator.reset();
  }
  std::int64_t submit_program(const std::string& program) {
    auto r = submit(program, "text/x-gcode", "p.nc", R"({"machine": "mb1"})");
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).value("id", std::int64_t{-1});
  }
  json action(std::int64_t id, const std::string& what) {
    auto r = call("POST", "/api/jobs/" + std::to_string(id) + "/" + what);
    EXPECT_EQ(r.status, 200) << what << ": " << r.body;
    return json_of(r);
  }
  json machine() { return json_of(call("GET", "/api/machines/mb1")); }
  void wait_machine_free() {
    DaemonFixture::wait_machine_free("mb1");
    EXPECT_FALSE(daemon->jobs().machine_current_job("mb1").has_value());
  }
  json run_to_done(const std::string& program) {
    const auto id = submit_program(program);
    wait_state(id, "waiting");
    action(id, "start");
    return wait_state(id, "done");
  }

  std::unique_ptr<sim::ModbusSimulator> simulator;
};

TEST_F(ModbusMachine, GcodeJobStreamsOverModbusTcpLineForLine) {
  start_with(0);  // instant motion
  auto m = machine();
  EXPECT_EQ(m["transport"]["kind"], "modbus-tcp");
  EXPECT_EQ(m["transport"]["unit_id"], 1);
  EXPECT_EQ(m["link"], "idle");
  const std::string program = test::square_program(3);
  auto done = run_to_done(program);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["lines_acked"], done["lines_total"]);
  EXPECT_EQ(done["lines_sent"], done["lines_total"]);
  EXPECT_EQ(done["progress_percent"], 100.0);
  EXPECT_EQ(simulator->executed_lines(), texts(program));
  // The last status block: idle at the program's end point (X0 Y0 Z5).
  m = machine();
  EXPECT_EQ(m["link"], "idle");
  EXPECT_EQ(m["controller_state"], "idle");
  EXPECT_EQ(m["position_mm"], (json{{"x", 0.0}, {"y", 0.0}, {"z", 5.0}})) << m.dump();
  EXPECT_EQ(m["machine_position_mm"], m["position_mm"]);
  // A second job on the same machine (a fresh connection) also streams every line.
  const std::string second = long_program(8);
  ASSERT_EQ(run_to_done(second)["state"], "done");
  auto all = texts(program);
  for (auto& l : texts(second)) all.push_back(l);
  EXPECT_EQ(simulator->executed_lines(), all);
}

TEST_F(ModbusMachine, PauseHoldsTheControllerAndResumeLosesNoLine) {
  start_with(25);
  const std::string program = long_program(120);
  const auto id = submit_program(program);
  wait_state(id, "waiting");
  action(id, "start");
  EXPECT_EQ(wait_state(id, "streaming")["state"], "streaming");
  ASSERT_TRUE(wait_acked(id, 10));
  EXPECT_EQ(action(id, "pause")["state"], "paused");
  // The hold command is taken (the master's next transaction), then nothing executes.
  EXPECT_TRUE(wait_for_event(
      [&] { return simulator->status().state == protocol::modbus::ControllerState::hold; }));
  wait_events("progress", 1);
  const auto held = simulator->executed_lines().size();
  EXPECT_EQ(simulator->status().state, protocol::modbus::ControllerState::hold);
  wait_events("progress", 2);
  EXPECT_EQ(simulator->executed_lines().size(), held);  // nothing executes while held
  EXPECT_LT(held, texts(program).size());
  EXPECT_GT(held, 0u);
  auto j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  EXPECT_EQ(j["state"], "paused");
  EXPECT_GT(j["lines_acked"].get<int>(), 0);
  auto m = machine();
  EXPECT_EQ(m["link"], "streaming");
  EXPECT_EQ(m["controller_state"], "hold");
  EXPECT_EQ(m["current_job"], id);
  // Held, the machine stands still: the reported position is the simulator's, and not zero.
  const auto um = simulator->status().position_um;
  EXPECT_EQ(m["position_mm"],
            (json{{"x", um[0] / 1000.0}, {"y", um[1] / 1000.0}, {"z", um[2] / 1000.0}}))
      << m.dump();
  EXPECT_EQ(um[2], -1000);  // at cutting depth, on the square
  EXPECT_EQ(action(id, "resume")["state"], "streaming");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(simulator->executed_lines(), texts(program));
}

TEST_F(ModbusMachine, CancelMidStreamHoldsAndResetsThenTakesTheNextJob) {
  start_with(25);
  const std::string program = long_program(400);
  const auto id = submit_program(program);
  wait_state(id, "waiting");
  action(id, "start");
  wait_state(id, "streaming");
  ASSERT_TRUE(wait_acked(id, 10));
  EXPECT_EQ(action(id, "cancel")["state"], "cancelled");
  wait_machine_free();
  auto j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  EXPECT_EQ(j["state"], "cancelled");
  EXPECT_EQ(j["error"]["code"], "cancelled");
  EXPECT_EQ(simulator->status().reset_count, 1);  // the soft reset dropped the queued lines
  const auto ran = simulator->executed_lines().size();
  EXPECT_GT(ran, 0u);
  EXPECT_LT(ran, texts(program).size());
  EXPECT_EQ(machine()["link"], "idle");
  const std::string next = test::square_program(1);
  ASSERT_EQ(run_to_done(next)["state"], "done");
  auto executed = simulator->executed_lines();
  EXPECT_EQ(std::vector<std::string>(executed.begin() + static_cast<long>(ran), executed.end()),
            texts(next));
}

TEST_F(ModbusMachine, RejectedLinePausesWithCodeAndLineAndResumeSkipsIt) {
  sim::ModbusFaults faults;
  faults.error_at_line = 6;
  faults.error_code = 20;
  start_with(0, faults);
  const std::string program = test::square_program(3);
  const auto lines = wire(program);
  const auto id = submit_program(program);
  wait_state(id, "waiting");
  action(id, "start");
  auto paused = wait_state(id, "paused");
  ASSERT_EQ(paused["state"], "paused") << paused.dump();
  EXPECT_EQ(paused["error"]["code"], "controller_error");
  EXPECT_EQ(paused["error"]["line"], static_cast<int>(lines[5].source_line));
  EXPECT_EQ(simulator->status().state, protocol::modbus::ControllerState::error);
  EXPECT_EQ(call("GET", "/api/health").status, 200);
  EXPECT_EQ(action(id, "resume")["state"], "streaming");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_TRUE(done["error"].is_null()) << done.dump();
  auto expected = texts(program);
  expected.erase(expected.begin() + 5);
  EXPECT_EQ(simulator->executed_lines(), expected);
}

TEST_F(ModbusMachine, StreamsOverModbusRtuOnAPty) {
  start_with(0, {}, true);
  auto m = machine();
  EXPECT_EQ(m["transport"]["kind"], "modbus-rtu");
  EXPECT_EQ(m["transport"]["unit_id"], 7);
  const std::string program = long_program(40);
  auto done = run_to_done(program);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(simulator->executed_lines(), texts(program));
  EXPECT_EQ(machine()["controller_state"], "idle");
}

TEST_F(ModbusMachine, UnreachableControllerInterruptsTheJobAndTheDaemonKeepsServing) {
  start_with(0);
  simulator->stop();  // nothing listens on the configured port any more
  const auto id = submit_program(test::square_program(1));
  wait_state(id, "waiting");
  action(id, "start");
  auto j = wait_state(id, "interrupted");
  EXPECT_EQ(j["state"], "interrupted") << j.dump();
  EXPECT_TRUE(j["error"].is_object()) << j.dump();
  EXPECT_EQ(j["lines_acked"], 0);
  auto m = machine();
  EXPECT_EQ(m["link"], "error");
  EXPECT_FALSE(m["last_error"].get<std::string>().empty());
  EXPECT_EQ(call("GET", "/api/health").status, 200);
}

}  // namespace
}  // namespace basso::server

namespace basso::server {
namespace {

TEST(ModbusMachineConfig, TheExampleMachineFileIsValid) {
  std::ifstream in(BASSO_SOURCE_DIR "/examples/bassod-machines/modbus-router.json");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<Error> errors;
  auto m = parse_machine(text.str(), "modbus-router.json", errors);
  ASSERT_TRUE(errors.empty()) << errors.front().to_string();
  EXPECT_EQ(m.transport.kind, TransportKind::modbus_tcp);
  EXPECT_EQ(m.transport.port, 1502);
  EXPECT_EQ(m.transport.unit_id, 1);
  auto link = make_machine_link(m);  // wired: a link, not "unsupported"
  ASSERT_TRUE(link) << link.error().to_string();
  EXPECT_EQ((*link)->status().link, "idle");
}

}  // namespace
}  // namespace basso::server
