// Jobs streamed to in-process simulated GRBL machines over real HTTP: the simulator's executed
// lines equal the program; pause/resume and cancel mid-stream; two machines at once; retry from
// a line with the safe preamble; many status clients while streaming.
#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "basso/protocol/stream_program.h"
#include "basso/server/resume.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;
using test::DaemonFixture;

// The lines GRBL receives for `program`: cleaned as the streamer cleans them.
std::vector<std::string> wire_lines(const std::string& program) {
  std::vector<std::string> out;
  std::istringstream in(program);
  for (std::string line; std::getline(in, line);)
    if (auto c = protocol::clean_gcode_line(line); !c.empty()) out.push_back(c);
  return out;
}

// What the simulator executes for one streamed program: its lines, then the streamer's end-of-job
// sync `G4 P0.01` (grbl_streamer.h, sync_at_end).
std::vector<std::string> streamed(const std::string& program) {
  auto lines = wire_lines(program);
  lines.push_back("G4P0.01");
  return lines;
}

// A program of `moves` 10 mm feed moves around a square: long enough to act on mid-stream.
std::string long_program(int moves) {
  std::string p = "G21 G90\nM3 S12000\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F600\n";
  const char* corners[] = {"X10 Y0", "X10 Y10", "X0 Y10", "X0 Y0"};
  for (int i = 0; i < moves; ++i) p += std::string("G1 ") + corners[i % 4] + " F1200\n";
  p += "G0 Z5\nM5\n";
  return p;
}

class Streaming : public DaemonFixture {
 protected:
  void SetUp() override {
    // router1 fast (1000x), router2 slow enough (25x: a 10 mm move at F1200 takes 20 ms) to act on.
    start("", {{"router1", test::sim_machine("router1", 1000.0)},
               {"router2", test::sim_machine("router2", 25.0)}});
  }
  std::int64_t submit_program(const std::string& program, const std::string& machine) {
    auto r = submit(program, "text/x-gcode", "p.nc", R"({"machine": ")" + machine + R"("})");
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r)["id"];
  }
  json action(std::int64_t id, const std::string& what, const std::string& body = {}) {
    auto r = call("POST", "/api/jobs/" + std::to_string(id) + "/" + what, body,
                  body.empty() ? "" : "application/json");
    EXPECT_EQ(r.status, 200) << what << ": " << r.body;
    return json_of(r);
  }
  std::vector<std::string> executed(const std::string& machine) {
    return daemon->jobs().link(machine)->executed_lines();
  }
};

TEST_F(Streaming, GcodeJobStreamsToTheSimulatorLineForLine) {
  const std::string program = test::square_program(3);
  const auto id = submit_program(program, "router1");
  EXPECT_EQ(wait_state(id, "waiting")["state"], "waiting");
  // It needs a start: a later job that is started streams first, this one stays waiting.
  const std::string other = test::square_program(1);
  const auto started = submit_program(other, "router1");
  wait_state(started, "waiting");
  action(started, "start");
  ASSERT_EQ(wait_state(started, "done")["state"], "done");
  EXPECT_EQ(json_of(call("GET", "/api/jobs/" + std::to_string(id)))["state"], "waiting");
  action(id, "start");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["lines_acked"], done["lines_total"]);
  EXPECT_EQ(done["progress_percent"], 100.0);
  auto both = streamed(other);
  for (const auto& l : streamed(program)) both.push_back(l);
  EXPECT_EQ(executed("router1"), both);
}

TEST_F(Streaming, PauseAndResumeMidStreamLosesNoLine) {
  const std::string program = long_program(120);
  const auto id = submit_program(program, "router2");
  wait_state(id, "waiting");
  action(id, "start");
  EXPECT_EQ(wait_state(id, "streaming")["state"], "streaming");
  ASSERT_TRUE(wait_acked(id, 10));
  EXPECT_EQ(action(id, "pause")["state"], "paused");
  wait_events("progress", 2);  // the runner keeps reporting while the machine holds
  const auto held = daemon->jobs().link("router2")->executed_lines().size();
  wait_events("progress", 2);
  // Feed hold: the controller may still take lines into its buffer, but motion stops; nothing is
  // lost or repeated when it resumes.
  EXPECT_LT(held, wire_lines(program).size());
  EXPECT_EQ(json_of(call("GET", "/api/jobs/" + std::to_string(id)))["state"], "paused");
  EXPECT_EQ(action(id, "resume")["state"], "streaming");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(executed("router2"), streamed(program));
}

TEST_F(Streaming, CancelMidStreamHoldsThenResets) {
  const std::string program = long_program(400);
  const auto id = submit_program(program, "router2");
  wait_state(id, "waiting");
  action(id, "start");
  wait_state(id, "streaming");
  ASSERT_TRUE(wait_acked(id, 10));
  EXPECT_EQ(action(id, "cancel")["state"], "cancelled");
  EXPECT_TRUE(wait_machine_free("router2"));  // abort: hold, wait for the stop, soft reset
  auto j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  EXPECT_EQ(j["state"], "cancelled");
  EXPECT_EQ(j["error"]["code"], "cancelled");
  const auto ran = executed("router2").size();
  EXPECT_GT(ran, 0u);
  EXPECT_LT(ran, wire_lines(program).size());
  EXPECT_FALSE(daemon->jobs().machine_current_job("router2").has_value());
  // The machine takes the next job.
  const auto next = submit_program(test::square_program(1), "router2");
  wait_state(next, "waiting");
  action(next, "start");
  EXPECT_EQ(wait_state(next, "done")["state"], "done");
}

TEST_F(Streaming, TwoMachinesStreamConcurrentlyFromTheirOwnQueues) {
  const std::string p1 = long_program(60), p2 = long_program(40);
  const auto a = submit_program(p1, "router2");
  const auto b = submit_program(p2, "router1");
  const auto a2 = submit_program(test::square_program(1), "router2");  // queued behind a
  wait_state(a, "waiting");
  wait_state(b, "waiting");
  wait_state(a2, "waiting");
  action(a, "start");
  action(b, "start");
  action(a2, "start");  // router2 is busy with a: a2 waits in router2's queue
  EXPECT_EQ(wait_state(b, "done")["state"], "done");
  EXPECT_EQ(wait_state(a, "done")["state"], "done");
  EXPECT_EQ(wait_state(a2, "done")["state"], "done");
  EXPECT_EQ(executed("router1"), streamed(p2));
  auto lines2 = streamed(p1);
  for (auto& l : streamed(test::square_program(1))) lines2.push_back(l);
  EXPECT_EQ(executed("router2"), lines2);
}

TEST_F(Streaming, RetryFromALineStreamsThePreambleThenTheRest) {
  const std::string program = long_program(20);
  const auto id = submit_program(program, "router1");
  wait_state(id, "waiting");
  action(id, "start");
  ASSERT_EQ(wait_state(id, "done")["state"], "done");
  const auto before = executed("router1").size();
  auto r = action(id, "retry", R"({"from_line": 12})");
  EXPECT_EQ(r["state"], "waiting");
  EXPECT_EQ(r["resume_from_line"], 12);
  action(id, "start");
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  auto all = executed("router1");
  std::vector<std::string> resumed(all.begin() + static_cast<long>(before), all.end());
  MachineConfig machine;  // the fixture's sim machines: grbl, safe Z 5 mm
  auto plan = plan_resume(program, 12, machine);
  ASSERT_TRUE(plan) << plan.error().to_string();
  EXPECT_EQ(resumed, streamed(plan->text));
  EXPECT_EQ(resumed.at(0), "G21G90G91.1G94G17");
  EXPECT_EQ(resumed.at(1), "G54G0Z5");  // retract first, then the spindle
  EXPECT_EQ(resumed.at(2), "M3S12000");
  EXPECT_EQ(done["lines_acked"], done["lines_total"]);
  auto bad = call("POST", "/api/jobs/" + std::to_string(id) + "/retry", R"({"from_line": 999})",
                  "application/json");
  EXPECT_EQ(bad.status, 422);
}

TEST_F(Streaming, RetryFromALineThePreambleCannotMakeSafeIs422AtOnce) {
  // Line 4 starts where G28 left the tool: the controller's stored home, unknown to basso.
  const std::string program = "G21 G90\nG0 X10 Y10 Z5\nG28\nM3 S1000\nG1 X20 Z-1 F900\nM5\n";
  const auto id = submit_program(program, "router1");
  wait_state(id, "waiting");
  action(id, "start");
  ASSERT_EQ(wait_state(id, "done")["state"], "done");
  auto r = call("POST", "/api/jobs/" + std::to_string(id) + "/retry", R"({"from_line": 4})",
                "application/json");
  EXPECT_EQ(r.status, 422) << r.body;
  auto j = json_of(r);
  EXPECT_EQ(j["error"]["code"], "unsupported");
  EXPECT_EQ(j["error"]["line"], 3);
  EXPECT_EQ(json_of(call("GET", "/api/jobs/" + std::to_string(id)))["state"], "done");  // unchanged
}

TEST_F(Streaming, TwoHundredStatusClientsWhileStreaming) {
  const std::string program = long_program(200);
  const auto id = submit_program(program, "router2");
  wait_state(id, "waiting");
  action(id, "start");
  wait_state(id, "streaming");
  std::atomic<int> ok{0}, bad{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 200; ++c)
    clients.emplace_back([&] {
      HttpClient status_client(ServerUrl{"127.0.0.1", daemon->port()});
      for (int i = 0; i < 5; ++i) {
        auto r = status_client.request("GET", "/api/jobs/" + std::to_string(id));
        (r && r->status == 200 ? ok : bad)++;
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok.load(), 1000);
  EXPECT_EQ(bad.load(), 0);
  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done");
  EXPECT_EQ(executed("router2"), streamed(program));
}

TEST_F(Streaming, ImageJobGeneratesReliefProgramReportAndStreams) {
  std::ifstream in(BASSO_SOURCE_DIR "/examples/emblem.png", std::ios::binary);
  std::stringstream png;
  png << in.rdbuf();
  const std::string spec = R"({"machine": "router1",
    "bas_relief": {"width_mm": 24, "pitch_mm": 0.4, "depth_mm": 2},
    "stock": {"thickness_mm": 10},
    "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1.5}]})";
  auto r = submit(png.str(), "image/png", "emblem.png", spec);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  auto waiting = wait_state(id, "waiting");
  ASSERT_EQ(waiting["state"], "waiting") << waiting.dump();
  for (const char* stage : {"relief", "toolpath", "gcode", "dry_run", "total"})
    EXPECT_TRUE(waiting["stage_timings"].contains(stage)) << stage;
  const std::string base = "/api/jobs/" + std::to_string(id) + "/files/";
  for (const char* f : {"relief.png", "relief.stl", "preview.png", "carved.png", "error-map.png"}) {
    auto file = call("GET", base + f);
    EXPECT_EQ(file.status, 200) << f;
    EXPECT_GT(file.body.size(), 100u) << f;
  }
  EXPECT_EQ(call("GET", base + "relief.stl").header("content-type"), "model/stl");
  auto report = json_of(call("GET", base + "report.json"));
  EXPECT_EQ(report["relief"]["cols"], 61);
  EXPECT_TRUE(report.contains("dry_run"));
  const std::string program = call("GET", base + "program.nc").body;
  ASSERT_FALSE(program.empty());
  action(id, "start");
  auto done = wait_state(id, "done", std::chrono::seconds(120));
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(executed("router1"), streamed(program));
}

}  // namespace
}  // namespace basso::server
