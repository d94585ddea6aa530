// bassod as a child process: SIGKILL during streaming and during generation, restart, and the
// states recovery promises (no job or artifact lost); graceful SIGTERM; refusal to start.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "basso/server/job_store.h"
#include "e2e/artifact_check.h"
#include "e2e/daemon_api.h"
#include "e2e/daemon_process.h"
#include "server/test_util.h"

namespace basso::e2e {
namespace {

using cli::HttpClient;
using cli::ServerUrl;
using nlohmann::json;

class DaemonRecovery : public ::testing::Test {
 protected:
  void SetUp() override { config = write_slow_machine_config(dir); }
  HttpClient connect(int port) { return HttpClient(ServerUrl{"127.0.0.1", port}); }

  server::test::TempDir dir;
  std::filesystem::path config;
};

TEST_F(DaemonRecovery, KilledWhileStreamingTheJobIsInterruptedAtItsLastAckedLine) {
  const std::string program = square_moves_program(300);
  std::int64_t id = 0;
  {
    DaemonProcess d(config, dir.path());
    const int port = d.start();
    ASSERT_GT(port, 0) << d.log();
    auto c = connect(port);
    id = submit_job(c, program, "text/x-gcode", R"({"machine": "slow"})");
    poll_job(c, id, [](const json& j) { return j["state"] == "waiting"; });
    EXPECT_EQ(post_action(c, id, "start"), 200);
    // Wait for a progress checkpoint with acknowledged lines, then kill without warning.
    auto j = poll_job(
        c, id, [](const json& x) { return x["state"] == "streaming" && x["lines_acked"] > 10; });
    ASSERT_EQ(j["state"], "streaming") << j.dump();
    d.signal(SIGKILL);
    EXPECT_EQ(d.wait(), 128 + SIGKILL);
  }
  const std::string stored_program =
      slurp(dir.path() / "data/jobs" / std::to_string(id) / "program.nc");
  EXPECT_EQ(stored_program, program);  // the artifact survived intact
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  auto c = connect(port);
  auto j = get_job(c, id);
  EXPECT_EQ(j["state"], "interrupted") << j.dump();
  const std::int64_t last = j["last_acked_line"];
  EXPECT_GT(last, 10);
  EXPECT_LT(last, 305);
  EXPECT_NE(j["error"]["message"].get<std::string>().find(
                "line " + std::to_string(j["lines_acked"].get<int>())),
            std::string::npos)
      << j.dump();
  EXPECT_NE(d.log().find("recovered job " + std::to_string(id) + ": streaming -> interrupted"),
            std::string::npos);
  // Nothing resumes by itself; the operator retries from the line after the last acknowledged.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(get_job(c, id)["state"], "interrupted");
  EXPECT_EQ(post_action(c, id, "retry", R"({"from_line": )" + std::to_string(last + 1) + "}"), 200);
  EXPECT_EQ(get_job(c, id)["state"], "waiting");
  EXPECT_EQ(post_action(c, id, "start"), 200);
  auto done = poll_job(
      c, id, [](const json& x) { return x["state"] == "done" || x["state"] == "failed"; },
      std::chrono::seconds(60), std::chrono::milliseconds(50));
  EXPECT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["lines_acked"], done["lines_total"]);
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0) << d.log();
}

TEST_F(DaemonRecovery, KilledWhileGeneratingTheJobIsRegenerated) {
  const std::string png = slurp(BASSO_SOURCE_DIR "/examples/portrait.png");
  // Fine enough that generation takes a while (relief + raster + dry run at 0.1 mm).
  const std::string spec =
      R"({"machine": "slow", "bas_relief": {"width_mm": 60, "pitch_mm": 0.1, "depth_mm": 3},
      "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.3}]})";
  std::int64_t id = 0;
  {
    DaemonProcess d(config, dir.path());
    const int port = d.start();
    ASSERT_GT(port, 0) << d.log();
    auto c = connect(port);
    id = submit_job(c, png, "image/png", spec);
    auto j = poll_job(
        c, id, [](const json& x) { return x["state"] != "queued"; }, std::chrono::seconds(60),
        std::chrono::milliseconds(2));
    ASSERT_EQ(j["state"], "generating") << j.dump();
    d.signal(SIGKILL);
    d.wait();
  }
  {  // What the crash left: the committed state, generating.
    auto store = server::JobStore::open(dir.path() / "data/basso.db");
    ASSERT_TRUE(store);
    ASSERT_EQ((*store)->get(id)->state, server::JobState::generating);
  }
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  auto c = connect(port);
  auto j = poll_job(
      c, id, [](const json& x) { return x["state"] == "waiting" || x["state"] == "failed"; },
      std::chrono::seconds(60), std::chrono::milliseconds(50));
  ASSERT_EQ(j["state"], "waiting") << j.dump();
  auto r = c.request("GET", "/api/jobs/" + std::to_string(id) + "/transitions");
  ASSERT_TRUE(r);
  EXPECT_NE(r->body.find("daemon restarted during generation: regenerating"), std::string::npos)
      << r->body;
  for (const char* f : {"relief.png", "relief.stl", "preview.png", "program.nc", "carved.png",
                        "error-map.png", "report.json"}) {
    auto file = c.request("GET", "/api/jobs/" + std::to_string(id) + "/files/" + f);
    ASSERT_TRUE(file);
    EXPECT_EQ(file->status, 200) << f;
  }
  auto report = json::parse(slurp(dir.path() / "data/jobs" / std::to_string(id) / "report.json"),
                            nullptr, false);
  EXPECT_FALSE(report.is_discarded());
  d.signal(SIGINT);
  EXPECT_EQ(d.wait(), 0);
}

TEST_F(DaemonRecovery, SigtermWhileStreamingHoldsAndMarksTheJobInterrupted) {
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  auto c = connect(port);
  const auto id =
      submit_job(c, square_moves_program(300), "text/x-gcode", R"({"machine": "slow"})");
  poll_job(c, id, [](const json& j) { return j["state"] == "waiting"; });
  EXPECT_EQ(post_action(c, id, "start"), 200);
  poll_job(c, id, [](const json& x) { return x["lines_acked"] > 5; });
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0) << d.log();
  EXPECT_NE(d.log().find("shutting down"), std::string::npos);
  auto store = server::JobStore::open(dir.path() / "data/basso.db");
  ASSERT_TRUE(store);
  auto job = (*store)->get(id);
  EXPECT_EQ(job->state, server::JobState::interrupted);
  auto ts = (*store)->transitions(id);
  EXPECT_NE(ts.back().reason.find("daemon shutting down: feed hold"), std::string::npos)
      << ts.back().reason;
}

TEST_F(DaemonRecovery, RefusesToStartOnANonLoopbackBindWithoutTokenListingEveryProblem) {
  auto bad = dir.write("bad.json",
                       R"({"listen": "0.0.0.0:0", "data_dir": "data", "machines_dir": "machines",
                                        "workers": 0, "limits": {"max_queued_jobs": 0}})");
  ::unsetenv("BASSO_API_TOKEN");
  DaemonProcess d(bad, dir.path());
  EXPECT_EQ(d.start(), -1);
  EXPECT_EQ(d.wait(), 2);
  const std::string log = d.log();
  EXPECT_NE(log.find("api_token"), std::string::npos) << log;
  EXPECT_NE(log.find("workers"), std::string::npos) << log;
  EXPECT_NE(log.find("limits.max_queued_jobs"), std::string::npos) << log;
  DaemonProcess override_listen(config, dir.path());
  EXPECT_EQ(override_listen.start({"--listen", "0.0.0.0:0"}), -1);
  EXPECT_EQ(override_listen.wait(), 2);
}

}  // namespace
}  // namespace basso::e2e
