// The error-triggered pause at the daemon level: a `sim` machine told by its config to answer
// error:N on line K (transport.faults, basso/sim/grbl_faults.h). The job goes to paused with the
// error's code and program line in GET /api/jobs/{id}; the daemon keeps serving; resume continues
// with the next line (the rejected one is not executed) and cancel feed-holds and resets.
#include <sstream>
#include <thread>

#include "basso/protocol/stream_program.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;
using test::DaemonFixture;

std::string sim_with_faults(const std::string& name, const std::string& faults,
                            double speedup = 1000.0) {
  return R"({"name": ")" + name + R"(", "transport": {"kind": "sim", "baud": 0, "sim_speedup": )" +
         std::to_string(speedup) + R"(, "faults": )" + faults + "}}";
}

// The lines the controller receives for `program` (cleaned as the streamer cleans them).
std::vector<protocol::ProgramLine> wire(const std::string& program) {
  auto p = protocol::prepare_program(program, "p.nc");
  EXPECT_TRUE(p) << p.error().to_string();
  return p ? p->lines : std::vector<protocol::ProgramLine>{};
}

std::vector<std::string> texts(const std::vector<protocol::ProgramLine>& lines) {
  std::vector<std::string> out;
  for (const auto& l : lines) out.push_back(l.text);
  return out;
}

class FaultPause : public DaemonFixture {
 protected:
  std::int64_t submit_program(const std::string& program, const std::string& machine) {
    auto r = submit(program, "text/x-gcode", "p.nc", R"({"machine": ")" + machine + R"("})");
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).value("id", std::int64_t{-1});
  }
  json action(std::int64_t id, const std::string& what) {
    auto r = call("POST", "/api/jobs/" + std::to_string(id) + "/" + what);
    EXPECT_EQ(r.status, 200) << what << ": " << r.body;
    return json_of(r);
  }
  json job(std::int64_t id) { return json_of(call("GET", "/api/jobs/" + std::to_string(id))); }
  void expect_serving() {
    EXPECT_EQ(call("GET", "/api/health").status, 200);
    EXPECT_EQ(call("GET", "/api/machines/router1").status, 200);
    EXPECT_EQ(call("GET", "/api/jobs").status, 200);
  }
};

TEST_F(FaultPause, ControllerErrorPausesWithCodeAndLineAndResumeContinuesWithTheNextLine) {
  start("", {{"router1", sim_with_faults("router1", R"(["error@7:20"])")}});
  const std::string program = test::square_program(3);
  const auto lines = wire(program);
  ASSERT_GT(lines.size(), 7u);
  const int bad_line = static_cast<int>(lines[6].source_line);  // the 7th line the controller gets
  const auto id = submit_program(program, "router1");
  wait_state(id, "waiting");
  action(id, "start");
  auto paused = wait_state(id, "paused");
  ASSERT_EQ(paused["state"], "paused") << paused.dump();
  ASSERT_TRUE(paused["error"].is_object()) << paused.dump();
  EXPECT_EQ(paused["error"]["code"], "controller_error");
  EXPECT_EQ(paused["error"]["line"], bad_line);
  EXPECT_NE(paused["error"]["message"].get<std::string>().find("error:20"), std::string::npos)
      << paused.dump();
  ASSERT_FALSE(paused["warnings"].empty());
  EXPECT_NE(paused["warnings"].back().get<std::string>().find("controller error"),
            std::string::npos);
  // It stays paused (the streamer never resumes on its own) and the daemon keeps serving.
  wait_events("progress", 2);  // the runner keeps reporting while the machine holds
  EXPECT_EQ(job(id)["state"], "paused");
  expect_serving();
  auto transitions = json_of(call("GET", "/api/jobs/" + std::to_string(id) + "/transitions"));
  EXPECT_NE(transitions.dump().find("controller error"), std::string::npos) << transitions.dump();

  EXPECT_EQ(action(id, "resume")["state"], "streaming");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_TRUE(done["error"].is_null()) << done.dump();  // continued past it: no longer in error
  EXPECT_EQ(done["lines_acked"], done["lines_total"]);
  // Every line but the rejected one executed, in order, then the streamer's end-of-job sync.
  auto expected = texts(lines);
  expected.erase(expected.begin() + 6);
  expected.push_back("G4P0.01");
  EXPECT_EQ(daemon->jobs().link("router1")->executed_lines(), expected);
}

TEST_F(FaultPause, CancelDuringAnErrorPauseResetsAndTheMachineTakesTheNextJob) {
  start("", {{"router1", sim_with_faults("router1", R"(["error@5:33"])")}});
  const auto id = submit_program(test::square_program(4), "router1");
  wait_state(id, "waiting");
  action(id, "start");
  auto paused = wait_state(id, "paused");
  ASSERT_EQ(paused["state"], "paused") << paused.dump();
  EXPECT_EQ(paused["error"]["code"], "controller_error");
  EXPECT_EQ(paused["error"]["line"],
            static_cast<int>(wire(test::square_program(4))[4].source_line));
  EXPECT_EQ(action(id, "cancel")["state"], "cancelled");
  wait_machine_free("router1");
  EXPECT_FALSE(daemon->jobs().machine_current_job("router1").has_value());
  auto j = job(id);
  EXPECT_EQ(j["state"], "cancelled");
  EXPECT_EQ(j["error"]["code"], "cancelled");
  const auto ran = daemon->jobs().link("router1")->executed_lines().size();
  EXPECT_LT(ran, wire(test::square_program(4)).size());
  expect_serving();
  // A program shorter than the faulty line number streams to done on the same machine.
  const std::string short_program = "G21 G90\nG0 Z5\nM5\n";
  const auto next = submit_program(short_program, "router1");
  wait_state(next, "waiting");
  action(next, "start");
  EXPECT_EQ(wait_state(next, "done")["state"], "done");
}

TEST_F(FaultPause, AnAlarmFailsTheJobWithTheAlarmCode) {
  start("", {{"router1", sim_with_faults("router1", R"(["alarm@4:2"])")}});
  const auto id = submit_program(test::square_program(2), "router1");
  wait_state(id, "waiting");
  action(id, "start");
  auto failed = wait_state(id, "failed");
  ASSERT_EQ(failed["state"], "failed") << failed.dump();
  EXPECT_EQ(failed["error"]["code"], "controller_alarm") << failed.dump();
  expect_serving();
  auto machine = json_of(call("GET", "/api/machines/router1"));
  EXPECT_EQ(machine["link"], "error");
  EXPECT_EQ(machine["transport"]["faults"], json::array({"alarm@4:2"}));
}

TEST(FaultConfig, FaultsAreValidatedAndOnlyForSimMachines) {
  std::vector<Error> errors;
  auto ok = parse_machine(
      R"({"name": "r", "transport": {"kind": "sim", "faults": ["error@12:20", "split"]}})",
      "r.json", errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(ok.transport.sim_faults, (std::vector<std::string>{"error@12:20", "split"}));

  auto field_of = [](const std::string& text) {
    std::vector<Error> e;
    parse_machine(text, "m.json", e);
    return e.empty() ? std::string("(none)") : e.front().field + ": " + e.front().message;
  };
  EXPECT_EQ(field_of(R"({"name": "r", "transport": {"kind": "sim", "faults": ["error@0:20"]}})")
                .rfind("transport.faults[0]: fault 'error@0:20'", 0),
            0u);
  EXPECT_EQ(field_of(R"({"name": "r", "transport": {"kind": "sim", "faults": ["ok", "bogus@3"]}})")
                .rfind("transport.faults[0]", 0),
            0u);
  EXPECT_EQ(field_of(R"({"name": "r", "transport": {"kind": "sim", "faults": "error@3"}})"),
            "transport.faults: must be an array of strings");
  EXPECT_EQ(field_of(R"({"name": "r", "transport": {"kind": "sim", "faults": [3]}})"),
            "transport.faults[0]: must be a string");
  EXPECT_EQ(
      field_of(
          R"({"name": "r", "transport": {"kind": "tcp", "host": "h", "port": 23, "faults": ["split"]}})"),
      "transport.faults: fault injection is only for transport sim");
  EXPECT_EQ(
      field_of(
          R"({"name": "r", "transport": {"kind": "modbus-tcp", "host": "h", "port": 502, "unit_id": 0}})"),
      "transport.unit_id: must be in 1..247");
  EXPECT_EQ(
      field_of(
          R"({"name": "r", "transport": {"kind": "modbus-rtu", "device": "/dev/ttyUSB0", "unit_id": 7}})"),
      "(none)");
}

}  // namespace
}  // namespace basso::server
