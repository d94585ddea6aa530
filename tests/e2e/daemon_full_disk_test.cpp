// A full disk while bassod writes artifacts (issue 18, crash safety): the data directory is a
// small tmpfs, filled until only a little is free, and an image job is submitted whose artifacts do
// not fit. The job must fail with an error that names the file and the cause, leave no partial
// artifact, the store must pass `PRAGMA integrity_check`, and the daemon must keep answering; once
// room is made the same job is retried and carved as usual.
//
// Mounting a tmpfs needs CAP_SYS_ADMIN (scripts/test.sh and CI run as root). Without it the test
// fails and says so; BASSO_FULL_DISK_TEST=off in the environment skips it explicitly.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "e2e/artifact_check.h"
#include "e2e/daemon_api.h"
#include "e2e/daemon_process.h"
#include "e2e/sqlite_check.h"
#include "server/test_util.h"

namespace basso::e2e {
namespace {

namespace fs = std::filesystem;
using cli::HttpClient;
using cli::ServerUrl;
using nlohmann::json;

// The tmpfs, unmounted (lazily, so an open file cannot keep it) when the test ends.
struct Mount {
  fs::path at;
  int error = 0;
  Mount(fs::path where, const std::string& options) : at(std::move(where)) {
    fs::create_directories(at);
    if (::mount("tmpfs", at.c_str(), "tmpfs", 0, options.c_str()) != 0) error = errno;
  }
  ~Mount() {
    if (error == 0) ::umount2(at.c_str(), MNT_DETACH);
  }
};

std::uint64_t free_bytes(const fs::path& p) {
  struct statvfs s {};
  return ::statvfs(p.c_str(), &s) == 0 ? std::uint64_t{s.f_bavail} * s.f_frsize : 0;
}

// Fills `file` until `keep` bytes or fewer are free on its file system.
void fill_until(const fs::path& file, std::uint64_t keep) {
  std::ofstream out(file, std::ios::binary | std::ios::app);
  const std::string block(4096, 'x');
  while (free_bytes(file.parent_path()) > keep && out.write(block.data(), block.size()))
    out.flush();
}

class DaemonFullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* opt = std::getenv("BASSO_FULL_DISK_TEST");
    if (opt && std::string(opt) == "off") GTEST_SKIP() << "BASSO_FULL_DISK_TEST=off: skipped";
    config = write_slow_machine_config(dir);
  }
  // Polls until the job is past generation, at most 2 minutes (a sanitizer build is slow).
  // ready is transient for a machine job (it moves on to waiting at once).
  static json wait_settled(HttpClient& c, std::int64_t id) {
    return poll_job(
        c, id,
        [](const json& j) {
          return j["state"] != "queued" && j["state"] != "generating" && j["state"] != "ready";
        },
        std::chrono::minutes(2));
  }

  server::test::TempDir dir;
  fs::path config;
};

TEST_F(DaemonFullDisk, ArtifactsOnAFullDiskFailTheJobClearlyAndTheDaemonKeepsServing) {
  Mount tmpfs(dir.path() / "data", "size=16m,mode=0755");
  ASSERT_EQ(tmpfs.error, 0) << "cannot mount a 16 MB tmpfs as the data directory ("
                            << std::strerror(tmpfs.error)
                            << "): this test needs CAP_SYS_ADMIN (root, as scripts/test.sh runs); "
                               "BASSO_FULL_DISK_TEST=off skips it explicitly";
  const fs::path data = dir.path() / "data";
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  HttpClient c(ServerUrl{"127.0.0.1", port});
  auto up = c.request("POST", "/api/uploads", slurp(BASSO_SOURCE_DIR "/examples/portrait.png"),
                      "image/png");
  ASSERT_TRUE(up && up->status == 201) << (up ? up->body : up.error().to_string());
  const std::string upload_id = json::parse(up->body)["upload_id"];
  // Fine enough that relief, preview and dry-run images take megabytes; 256 KB are left.
  const std::string job_request = R"({"upload_id": ")" + upload_id + R"(", "machine": "slow",
      "spec": {"bas_relief": {"width_mm": 80, "pitch_mm": 0.1, "depth_mm": 3},
               "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1}]}})";
  fill_until(data / "filler", 256 * 1024);

  auto sub = c.request("POST", "/api/jobs", job_request, "application/json");
  ASSERT_TRUE(sub && sub->status == 201) << (sub ? sub->body : sub.error().to_string());
  const std::int64_t id = json::parse(sub->body)["id"];
  const json failed = wait_settled(c, id);
  ASSERT_EQ(failed["state"], "failed") << failed.dump();
  const std::string message = failed["error"]["message"];
  EXPECT_NE(message.find(std::strerror(ENOSPC)), std::string::npos) << failed.dump();
  EXPECT_EQ(failed["error"]["code"], "io_error") << failed.dump();
  const std::string file = failed["error"].value("file", "");
  EXPECT_NE(file.find("jobs/" + std::to_string(id) + "/"), std::string::npos) << failed.dump();
  EXPECT_EQ(file.find(".part"), std::string::npos) << "names the temporary: " << file;
  // Nothing half-written: what is there is whole, no temporary is left.
  const auto problems = job_dir_problems(data / "jobs" / std::to_string(id), false);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  EXPECT_EQ(integrity_check(data / "basso.db"), "ok");

  // Still serving: health, the job list, and a clear refusal of an upload that cannot fit.
  auto health = c.request("GET", "/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  auto list = c.request("GET", "/api/jobs");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  fill_until(data / "filler", 0);
  auto refused = c.request("POST", "/api/uploads", slurp(BASSO_SOURCE_DIR "/examples/emblem.png"),
                           "image/png");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 507) << refused->body;
  EXPECT_NE(refused->body.find("file system is full"), std::string::npos) << refused->body;

  // Room made: the same job, retried, is carved with every artifact whole.
  fs::remove(data / "filler");
  auto retry = c.request("POST", "/api/jobs/" + std::to_string(id) + "/retry");
  ASSERT_TRUE(retry && retry->status == 200) << (retry ? retry->body : retry.error().to_string());
  const json ready = wait_settled(c, id);
  EXPECT_EQ(ready["state"], "waiting") << ready.dump();
  for (const char* f : {"relief.png", "preview.png", "program.nc", "carved.png", "report.json"})
    EXPECT_TRUE(fs::exists(data / "jobs" / std::to_string(id) / f)) << f;
  const auto after = job_dir_problems(data / "jobs" / std::to_string(id), false);
  EXPECT_TRUE(after.empty()) << ::testing::PrintToString(after);
  EXPECT_EQ(integrity_check(data / "basso.db"), "ok");
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0) << d.log();
}

}  // namespace
}  // namespace basso::e2e
