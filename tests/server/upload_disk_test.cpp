// Issue 18 item 3: a refused submission leaves no file, DELETE removes the job's input and
// artifacts, and limits.max_data_bytes refuses new uploads and jobs with 507 while the jobs
// already stored stay intact. Item 4: uploads are parsed off the I/O threads.
#include <thread>

#include "server/daemon_fixture.h"
#include "support/mesh_fixtures.h"

namespace basso::server {
namespace {

using test::DaemonFixture;
namespace fs = std::filesystem;

class UploadDisk : public DaemonFixture {
 protected:
  int files_under(const fs::path& sub) {
    int n = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(config.data_dir / sub, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      n += it->is_regular_file() ? 1 : 0;
    return n;
  }
};

TEST_F(UploadDisk, UnknownMachine422LeavesNoFile) {
  start();
  auto r = submit("G0 X1\n", "text/x-gcode", "a.nc", R"({"machine": "nope"})");
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(files_under("uploads"), 0);
}

TEST_F(UploadDisk, QueueFull429LeavesNoFile) {
  start(R"("limits": {"max_queued_jobs": 1})");
  auto first = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"machine": "router1"})");
  ASSERT_EQ(first.status, 201) << first.body;
  auto second = submit(test::square_program(), "text/x-gcode", "b.nc", R"({"machine": "router1"})");
  EXPECT_EQ(second.status, 429) << second.body;
  EXPECT_EQ(files_under("uploads"), 1);  // the first job's input only
}

TEST_F(UploadDisk, DeleteRemovesTheJobsInputAndArtifacts) {
  start();
  auto r = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"machine": "router1"})");
  ASSERT_EQ(r.status, 201) << r.body;
  const auto id = json_of(r)["id"].get<std::int64_t>();
  // A job for a machine passes through ready to waiting at once: wait for where it rests.
  ASSERT_EQ(wait_state(id, "waiting")["state"], "waiting");
  ASSERT_EQ(files_under("uploads"), 1);
  ASSERT_GT(files_under("jobs/" + std::to_string(id)), 0);
  EXPECT_EQ(call("DELETE", "/api/jobs/" + std::to_string(id)).status, 204);
  EXPECT_EQ(files_under("uploads"), 0);
  EXPECT_FALSE(fs::exists(config.data_dir / "jobs" / std::to_string(id)));
}

TEST_F(UploadDisk, DeleteKeepsAFileOfPostUploadsForOtherJobs) {
  start();
  auto up = call("POST", "/api/uploads", test::square_program(), "text/x-gcode");
  ASSERT_EQ(up.status, 201) << up.body;
  const std::string body = R"({"upload_id": ")" + json_of(up)["upload_id"].get<std::string>() +
                           R"(", "machine": "router1"})";
  auto job = call("POST", "/api/jobs", body, "application/json");
  ASSERT_EQ(job.status, 201) << job.body;
  const auto id = json_of(job)["id"].get<std::int64_t>();
  // A job for a machine passes through ready to waiting at once: wait for where it rests.
  ASSERT_EQ(wait_state(id, "waiting")["state"], "waiting");
  EXPECT_EQ(call("DELETE", "/api/jobs/" + std::to_string(id)).status, 204);
  EXPECT_EQ(files_under("uploads"), 1);
  EXPECT_EQ(call("POST", "/api/jobs", body, "application/json").status, 201);  // still usable
}

TEST_F(UploadDisk, DataBudgetReachedRefusesWith507AndKeepsEarlierJobs) {
  start(R"("limits": {"max_data_bytes": 2000000})");
  // G-code text of 700 KB: two fit with the store, the third would not.
  std::string program = "G21 G90\n";
  while (program.size() < 700'000) program += "G1 X10.000 Y10.000 F1000\n";
  std::vector<std::string> ids;
  for (int i = 0; i < 2; ++i) {
    auto up = call("POST", "/api/uploads", program, "text/x-gcode");
    ASSERT_EQ(up.status, 201) << up.body;
    ids.push_back(json_of(up)["upload_id"]);
  }
  auto over = call("POST", "/api/uploads", program, "text/x-gcode");
  EXPECT_EQ(over.status, 507) << over.body;
  EXPECT_EQ(json_of(over)["error"]["code"], "too_large");
  EXPECT_NE(json_of(over)["error"]["message"].get<std::string>().find("limits.max_data_bytes"),
            std::string::npos);
  auto job = submit(program, "text/x-gcode", "c.nc", R"({"machine": "router1"})");
  EXPECT_EQ(job.status, 507) << job.body;
  EXPECT_EQ(files_under("uploads"), 2);
  for (const auto& id : ids)
    EXPECT_EQ(fs::file_size(config.data_dir / "uploads" / (id + ".nc")), program.size());
  EXPECT_EQ(call("GET", "/api/health").status, 200);
}

TEST_F(UploadDisk, HealthIsAnsweredWhileBigUploadsAreChecked) {
  start(R"("limits": {"max_upload_bytes": 67108864, "max_mesh_bytes": 67108864})");
  const std::string mesh =
      basso::test::stl_binary(basso::test::icosphere(7));  // 16 MB, 327 680 triangles
  std::vector<int> statuses(2, 0);
  std::vector<std::thread> senders;
  senders.reserve(2);
  for (int i = 0; i < 2; ++i)
    senders.emplace_back([&, i] {
      HttpClient c(ServerUrl{"127.0.0.1", daemon->port()});
      auto r = c.request("POST", "/api/uploads", mesh, "model/stl");
      statuses[i] = r ? r->status : -1;
    });
  // Both bodies arrived and are being checked (bounded wait on the daemon's gauge) ...
  bool busy = false;
  for (int i = 0; i < 4000 && !busy; ++i) {
    busy = daemon->metrics().uploads_in_progress.load() > 0;
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(busy);
  // ... and health is answered meanwhile: before the checks are done (ordering, not a time).
  EXPECT_EQ(call("GET", "/api/health").status, 200);
  EXPECT_GT(daemon->metrics().uploads_in_progress.load(), 0);
  for (auto& t : senders) t.join();
  EXPECT_EQ(statuses[0], 201);
  EXPECT_EQ(statuses[1], 201);
}

}  // namespace
}  // namespace basso::server
