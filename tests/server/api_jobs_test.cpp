// The job API over real HTTP with G-code inputs (generation = program checks + run-time plan).
#include <atomic>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

class ApiJobs : public DaemonFixture {
 protected:
  void SetUp() override { start(); }
};

TEST_F(ApiJobs, DryRunGcodeJobReachesReadyWithProgramAndReport) {
  const std::string program = test::square_program();
  auto created =
      submit(program, "text/x-gcode", "square.nc", R"({"dry_run": true, "name": "square"})");
  ASSERT_EQ(created.status, 201) << created.body;
  auto j = json_of(created);
  EXPECT_EQ(created.header("location"), "/api/jobs/" + std::to_string(j["id"].get<int>()));
  EXPECT_EQ(j["name"], "square");
  EXPECT_EQ(j["input_kind"], "gcode");
  const std::int64_t id = j["id"];
  auto ready = wait_state(id, "ready");
  ASSERT_EQ(ready["state"], "ready") << ready.dump();
  EXPECT_EQ(ready["lines_total"], 16);  // the comment line is not streamed
  EXPECT_GT(ready["estimated_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(ready["stage_timings"].contains("total"));
  EXPECT_FALSE(ready["finished_at"].is_null());

  auto nc = call("GET", "/api/jobs/" + std::to_string(id) + "/files/program.nc");
  EXPECT_EQ(nc.status, 200);
  EXPECT_EQ(nc.body, program);
  EXPECT_EQ(nc.header("content-type"), "text/x-gcode; charset=utf-8");
  EXPECT_FALSE(nc.header("last-modified").empty());
  const std::string etag = nc.header("etag");
  ASSERT_FALSE(etag.empty());
  auto again = client->request("GET", "/api/jobs/" + std::to_string(id) + "/files/program.nc", "",
                               "", {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);

  auto report = call("GET", "/api/jobs/" + std::to_string(id) + "/files/report.json");
  EXPECT_EQ(report.header("content-type"), "application/json");
  auto r = json_of(report);
  EXPECT_EQ(r["program"]["lines"], 16);
  EXPECT_GT(r["run_time"]["planned_seconds"].get<double>(),
            r["run_time"]["feed_only_seconds"].get<double>() * 0.5);
  EXPECT_EQ(call("GET", "/api/jobs/" + std::to_string(id) + "/files/relief.png").status,
            404);  // none for G-code

  auto transitions = json_of(call("GET", "/api/jobs/" + std::to_string(id) + "/transitions"));
  ASSERT_EQ(transitions["transitions"].size(), 3u);
  EXPECT_EQ(transitions["transitions"][2]["to"], "ready");
}

TEST_F(ApiJobs, BadProgramFailsWithItsLine) {
  auto created =
      submit("G21\nG1 X10 F100\nG1 Q7\n", "text/x-gcode", "bad.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  auto j = wait_state(json_of(created)["id"], "failed");
  ASSERT_EQ(j["state"], "failed") << j.dump();
  EXPECT_EQ(j["error"]["line"], 3) << j.dump();
}

TEST_F(ApiJobs, ListFiltersPagesAndDeletes) {
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 4; ++i) {
    auto r = submit(test::square_program(), "text/x-gcode", "a.nc",
                    i % 2 ? R"({"dry_run": true})" : R"({"machine": "router1"})");
    ASSERT_EQ(r.status, 201);
    ids.push_back(json_of(r)["id"]);
  }
  for (auto id : ids) wait_state(id, id % 2 ? "waiting" : "ready");
  auto all = json_of(call("GET", "/api/jobs"));
  ASSERT_EQ(all["jobs"].size(), 4u);
  EXPECT_EQ(all["jobs"][0]["id"], ids.back());  // newest first
  auto mine = json_of(call("GET", "/api/jobs?machine=router1"));
  EXPECT_EQ(mine["jobs"].size(), 2u);
  auto waiting = json_of(call("GET", "/api/jobs?state=waiting"));
  EXPECT_EQ(waiting["jobs"].size(), 2u);
  auto page = json_of(call("GET", "/api/jobs?limit=1&offset=1"));
  ASSERT_EQ(page["jobs"].size(), 1u);
  EXPECT_EQ(page["jobs"][0]["id"], ids[2]);
  EXPECT_EQ(call("GET", "/api/jobs?state=bogus").status, 422);
  EXPECT_EQ(call("GET", "/api/jobs?limit=0").status, 422);
  EXPECT_EQ(call("DELETE", "/api/jobs/" + std::to_string(ids[0])).status, 204);
  EXPECT_EQ(call("GET", "/api/jobs/" + std::to_string(ids[0])).status, 404);
  EXPECT_FALSE(std::filesystem::exists(config.data_dir / "jobs" / std::to_string(ids[0])));
}

TEST_F(ApiJobs, JsonSubmissionReferencesAnEarlierUpload) {
  auto up = call("POST", "/api/uploads", test::square_program(), "text/x-gcode");
  ASSERT_EQ(up.status, 201) << up.body;
  const std::string upload_id = json_of(up)["upload_id"];
  auto created =
      call("POST", "/api/jobs", R"({"upload_id": ")" + upload_id + R"(", "dry_run": true})",
           "application/json");
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(wait_state(json_of(created)["id"], "ready")["state"], "ready");
  auto missing = call("POST", "/api/jobs", R"({"upload_id": "0123456789abcdef0123456789abcdef"})",
                      "application/json");
  EXPECT_EQ(missing.status, 422);
  EXPECT_EQ(json_of(missing)["error"]["field"], "upload_id");
  EXPECT_EQ(call("POST", "/api/jobs", R"({"upload_id": 5)", "application/json").status, 400);
}

TEST_F(ApiJobs, HealthMetricsMachinesAndCancelWhileWaiting) {
  auto h = json_of(call("GET", "/api/health"));
  EXPECT_EQ(h["status"], "ok");
  auto machines = json_of(call("GET", "/api/machines"));
  ASSERT_EQ(machines["machines"].size(), 1u);
  EXPECT_EQ(machines["machines"][0]["name"], "router1");
  EXPECT_EQ(machines["machines"][0]["transport"]["kind"], "sim");
  auto m = json_of(call("GET", "/api/machines/router1"));
  EXPECT_EQ(m["dialect"], "grbl");
  EXPECT_TRUE(m.contains("link"));

  auto created =
      submit(test::square_program(), "text/x-gcode", "a.nc", R"({"machine": "router1"})");
  const std::int64_t id = json_of(created)["id"];
  EXPECT_EQ(wait_state(id, "waiting")["state"], "waiting");
  auto cancelled = call("POST", "/api/jobs/" + std::to_string(id) + "/cancel");
  EXPECT_EQ(cancelled.status, 200);
  EXPECT_EQ(json_of(cancelled)["state"], "cancelled");
  auto metrics = call("GET", "/metrics");
  EXPECT_EQ(metrics.header("content-type"), "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_NE(metrics.body.find("basso_jobs{state=\"cancelled\"} 1"), std::string::npos)
      << metrics.body;
  EXPECT_NE(metrics.body.find("basso_generation_seconds_count 1"), std::string::npos);
  auto retried = json_of(call("POST", "/api/jobs/" + std::to_string(id) + "/retry"));
  EXPECT_EQ(retried["state"], "waiting");
  EXPECT_FALSE(retried["start_requested"].get<bool>());
}

TEST_F(ApiJobs, EventStreamDeliversStateChanges) {
  std::promise<void> opened;
  std::vector<std::string> states;
  std::thread follower([&] {
    HttpClient sse(ServerUrl{"127.0.0.1", daemon->port()});
    auto r = sse.follow_events(
        "/api/events",
        [&](const std::string& type, const std::string& data) {
          if (type != "job") return true;
          auto j = nlohmann::json::parse(data);
          states.push_back(j["state"]);
          return j["state"] != "ready";
        },
        std::chrono::seconds(30),
        [&] {
          opened.set_value();  // the server has subscribed the stream: nothing later is missed
          return true;
        });
    EXPECT_TRUE(r) << r.error().to_string();
  });
  ASSERT_EQ(opened.get_future().wait_for(std::chrono::seconds(30)), std::future_status::ready);
  auto created = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  follower.join();
  ASSERT_GE(states.size(), 3u);
  EXPECT_EQ(states.front(), "queued");
  EXPECT_EQ(states.back(), "ready");
}

class ApiAuth : public DaemonFixture {
 protected:
  void SetUp() override { start(R"("api_token": "s3cret-token-0123456789")"); }
};

TEST_F(ApiAuth, RequestsWithoutTheBearerTokenAre401) {
  HttpClient anonymous(ServerUrl{"127.0.0.1", daemon->port()});
  auto r = anonymous.request("GET", "/api/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->header("www-authenticate"), "Bearer realm=\"bassod\"");
  HttpClient wrong(ServerUrl{"127.0.0.1", daemon->port()}, "s3cret-token-0123456780");
  EXPECT_EQ(wrong.request("GET", "/api/jobs")->status, 401);
  EXPECT_EQ(anonymous.request("GET", "/api/health")->status, 200);
  EXPECT_EQ(call("GET", "/api/jobs").status, 200);  // the fixture's client sends the token
}

TEST(ConstantTime, ComparesWholeStrings) {
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_FALSE(constant_time_equal("abc", "abd"));
  EXPECT_FALSE(constant_time_equal("abc", "abcd"));
  EXPECT_FALSE(constant_time_equal("", "a"));
  EXPECT_TRUE(constant_time_equal("", ""));
}

}  // namespace
}  // namespace basso::server

namespace basso::server {
namespace {

class ApiCancelGenerating : public test::DaemonFixture {
 protected:
  // One worker: the next job is ready only after the cancelled generation has returned.
  void SetUp() override { start(R"("workers": 1, "limits": {"max_megapixels": 64})"); }
};

TEST_F(ApiCancelGenerating, CancelWhileGeneratingStopsAndTheResultIsDiscarded) {
  std::ifstream in(BASSO_SOURCE_DIR "/examples/portrait.png", std::ios::binary);
  std::stringstream png;
  png << in.rdbuf();
  const std::string spec =
      R"({"machine": "router1", "bas_relief": {"width_mm": 80, "pitch_mm": 0.1},
      "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.3}]})";
  auto r = submit(png.str(), "image/png", "portrait.png", spec);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  nlohmann::json j;
  j = wait_leaves(id, "queued");
  ASSERT_EQ(j["state"], "generating") << j.dump();
  auto c = call("POST", "/api/jobs/" + std::to_string(id) + "/cancel");
  EXPECT_EQ(c.status, 200);
  EXPECT_EQ(json_of(c)["state"], "cancelled");
  // The worker notices at its next stage boundary and takes the next job: a G-code dry run.
  auto next = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  auto n = wait_state(json_of(next)["id"], "ready");
  EXPECT_EQ(n["state"], "ready");
  auto after = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  EXPECT_EQ(after["state"], "cancelled");
  auto ts = json_of(call("GET", "/api/jobs/" + std::to_string(id) + "/transitions"))["transitions"];
  EXPECT_EQ(ts.back()["to"], "cancelled");
  for (const auto& t : ts) EXPECT_NE(t["to"], "ready");
}

}  // namespace
}  // namespace basso::server
