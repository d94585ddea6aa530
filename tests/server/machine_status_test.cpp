// GET /api/machines/{name} and the SSE `machine` events carry the controller's real status while
// a job streams to a simulated GRBL (position from its `<..|MPos:..|FS:..|WCO:..|Ov:..>` reports,
// controller state, feed, overrides), and the last known status after the job.
#include <atomic>
#include <cmath>
#include <future>
#include <thread>

#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;
using test::DaemonFixture;

// `moves` 10 mm feed moves around the square [0,10]² at Z-1, then a retract and a move to a
// distinctive end point (7.5, 3.25, 5) that the controller must report when the job is done.
std::string square_then_park(int moves) {
  std::string p = "G21 G90\nM3 S12000\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F600\n";
  const char* corners[] = {"X10 Y0", "X10 Y10", "X0 Y10", "X0 Y0"};
  for (int i = 0; i < moves; ++i) p += std::string("G1 ") + corners[i % 4] + " F1200\n";
  return p + "G0 Z5\nG0 X7.5 Y3.25\nM5\n";
}

bool on_the_path(const json& pos) {  // inside the program's envelope
  const double x = pos["x"], y = pos["y"], z = pos["z"];
  return x >= -1e-9 && x <= 10 + 1e-9 && y >= -1e-9 && y <= 10 + 1e-9 && z >= -1 - 1e-9 &&
         z <= 5 + 1e-9;
}

bool nonzero(const json& pos) {
  return std::abs(pos["x"].get<double>()) + std::abs(pos["y"].get<double>()) +
             std::abs(pos["z"].get<double>()) >
         1e-6;
}

class MachineStatusTest : public DaemonFixture {
 protected:
  void SetUp() override { start("", {{"router2", test::sim_machine("router2", 25.0)}}); }
  json machine() { return json_of(call("GET", "/api/machines/router2")); }
};

TEST_F(MachineStatusTest, PositionAndStateFollowTheControllerDuringAndAfterAStream) {
  // The SSE follower collects `machine` events that show the machine streaming away from zero.
  std::promise<void> open;
  std::vector<json> live_events;
  std::thread follower([&] {
    HttpClient sse(ServerUrl{"127.0.0.1", daemon->port()});
    auto r = sse.follow_events(
        "/api/events",
        [&](const std::string& type, const std::string& data) {
          if (type != "machine") return true;
          auto j = json::parse(data);
          if (j["link"] == "streaming" && nonzero(j["position_mm"])) live_events.push_back(j);
          return live_events.size() < 3;
        },
        std::chrono::seconds(30),
        [&] {
          open.set_value();  // subscribed: nothing published later is missed
          return true;
        });
    EXPECT_TRUE(r) << r.error().to_string();
  });
  ASSERT_EQ(open.get_future().wait_for(std::chrono::seconds(30)), std::future_status::ready);

  const std::string program = square_then_park(120);  // ~2.4 s at 25x
  auto r = submit(program, "text/x-gcode", "p.nc", R"({"machine": "router2"})");
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  wait_state(id, "waiting");
  auto before = machine();
  EXPECT_EQ(before["link"], "idle");
  EXPECT_FALSE(nonzero(before["position_mm"])) << before.dump();  // nothing reported yet
  ASSERT_EQ(call("POST", "/api/jobs/" + std::to_string(id) + "/start").status, 200);

  // While streaming: a moving, nonzero position inside the program's envelope, state Run.
  json during;
  int samples = 0, moving = 0;
  for (int i = 0; i < 400 && samples < 5; ++i) {
    during = machine();
    if (during["link"] == "streaming" && during["controller_state"] == "Run" &&
        nonzero(during["position_mm"])) {
      ++samples;
      EXPECT_TRUE(on_the_path(during["position_mm"])) << during.dump();
      EXPECT_EQ(during["current_job"], id);
      EXPECT_TRUE(during["machine_position_mm"].is_object()) << during.dump();
      EXPECT_GE(during["feed_mm_per_min"].get<double>(), 0.0);
      if (std::abs(during["position_mm"]["z"].get<double>() + 1) < 1e-9)
        ++moving;  // at cutting depth
    }
    // The next live status (about every 250 ms while streaming); none once the job has ended.
    if (!wait_events("machine", 1, std::chrono::seconds(5))) break;
  }
  EXPECT_GE(samples, 5) << during.dump();
  EXPECT_GE(moving, 1);
  follower.join();
  ASSERT_GE(live_events.size(), 3u);
  for (const auto& e : live_events) {
    EXPECT_TRUE(on_the_path(e["position_mm"])) << e.dump();
    EXPECT_EQ(e["current_job"], id);
  }

  auto done = wait_state(id, "done");
  ASSERT_EQ(done["state"], "done") << done.dump();
  // After: the last known status stays — the controller parked at the program's end point.
  auto after = machine();
  EXPECT_EQ(after["link"], "idle");
  EXPECT_EQ(after["controller_state"], "Idle");
  EXPECT_TRUE(after["current_job"].is_null());
  EXPECT_EQ(after["position_mm"], (json{{"x", 7.5}, {"y", 3.25}, {"z", 5.0}})) << after.dump();
  EXPECT_EQ(after["machine_position_mm"], after["position_mm"]);
  EXPECT_EQ(after["work_position_mm"], after["position_mm"]);  // the simulator's WCO is 0
  EXPECT_EQ(after["overrides_percent"], (json{{"feed", 100}, {"rapid", 100}, {"spindle", 100}}));
  EXPECT_EQ(after["feed_mm_per_min"], 0.0);  // standing still
  auto list = json_of(call("GET", "/api/machines"))["machines"];
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["position_mm"], after["position_mm"]);
}

}  // namespace
}  // namespace basso::server
