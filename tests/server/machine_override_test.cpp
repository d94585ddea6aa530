// POST /api/machines/{name}/override: GRBL's real-time feed and rapid overrides reach the
// simulated controller of the streaming job, whose status reports then show them.
#include <thread>

#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

class MachineOverride : public DaemonFixture {};

TEST_F(MachineOverride, FeedOverrideReachesTheControllerWhileStreaming) {
  start("", {{"router1", test::sim_machine("router1", 1.0)}});
  auto idle =
      call("POST", "/api/machines/router1/override", R"({"feed": "+10"})", "application/json");
  EXPECT_EQ(idle.status, 409) << idle.body;  // nothing streams yet
  auto created =
      submit(test::square_program(4), "text/x-gcode", "square.nc", R"({"machine": "router1"})");
  ASSERT_EQ(created.status, 201);
  const std::string id = std::to_string(json_of(created)["id"].get<int>());
  wait_state(std::stoi(id), "waiting");
  ASSERT_EQ(call("POST", "/api/jobs/" + id + "/start").status, 200);
  ASSERT_EQ(wait_state(std::stoi(id), "streaming")["state"], "streaming");
  for (const char* body : {R"({"feed": "+10"})", R"({"feed": "+10"})", R"({"rapid": 50})"}) {
    auto r = call("POST", "/api/machines/router1/override", body, "application/json");
    EXPECT_EQ(r.status, 202) << r.body;
  }
  nlohmann::json ov;
  for (int i = 0; i < 200; ++i) {  // the controller reports Ov: with the next status reports
    ov = json_of(call("GET", "/api/machines/router1"))["overrides_percent"];
    if (ov.is_object() && ov["feed"] == 120 && ov["rapid"] == 50) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(ov["feed"], 120) << ov.dump();
  EXPECT_EQ(ov["rapid"], 50) << ov.dump();
  EXPECT_EQ(call("POST", "/api/jobs/" + id + "/cancel").status, 200);
}

TEST_F(MachineOverride, RejectsBadRequests) {
  start();
  for (const char* body :
       {R"({"feed": "+5"})", R"({"feed": 10})", R"({"rapid": 75})", R"({"spindle": 10})",
        R"({"feed": "+10", "rapid": 50})", "[]", "not json"}) {
    auto r = call("POST", "/api/machines/router1/override", body, "application/json");
    EXPECT_EQ(r.status, 422) << body << " " << r.body;
    EXPECT_TRUE(json_of(r)["error"].contains("field")) << body;
  }
  EXPECT_EQ(
      call("POST", "/api/machines/nope/override", R"({"feed": "100"})", "application/json").status,
      404);
  EXPECT_EQ(call("GET", "/api/machines/router1/override").status, 405);
}

}  // namespace
}  // namespace basso::server
