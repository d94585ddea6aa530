// A SIGKILL during an upload (issue 18, crash safety): store_bytes writes `uploads/<id>.part-…`
// before renaming it, and a kill in between left that temporary for good (no later write reuses
// its name). bassod is killed at the moment the temporary of a large upload is seen on disk, then
// restarted: the temporary is gone (logged), and the uploads stored before are byte-identical and
// still usable by jobs.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "e2e/daemon_process.h"
#include "server/test_util.h"

namespace basso::e2e {
namespace {

namespace fs = std::filesystem;
using cli::HttpClient;
using cli::ServerUrl;
using nlohmann::json;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> temporaries(const fs::path& uploads) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(uploads, ec))
    if (e.path().filename().string().find(".part-") != std::string::npos) out.push_back(e.path());
  return out;
}

// True once a temporary holds bytes: a kill before the first write would leave an empty file,
// which proves less (the test once killed in that window and then found 0 bytes).
bool temporary_has_bytes(const fs::path& uploads) {
  for (const auto& p : temporaries(uploads)) {
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (!ec && size > 0) return true;
  }
  return false;
}

// A G-code upload (stored after a type check only, so the write is most of its handling).
json upload(HttpClient& c, const std::string& program) {
  auto r = c.request("POST", "/api/uploads", program, "text/x-gcode");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : r.error().to_string());
  return r && r->status == 201 ? json::parse(r->body) : json();
}

TEST(DaemonUploadKill, RegressionKillDuringUploadLeftItsTemporaryForGood) {
  server::test::TempDir dir;
  const auto config = write_slow_machine_config(dir);
  const fs::path uploads = dir.path() / "data/uploads";
  DaemonProcess daemon(config, dir.path());
  int port = daemon.start();
  ASSERT_GT(port, 0) << daemon.log();

  // Uploads stored before the kill: they must come through it whole.
  std::vector<std::pair<std::string, std::string>> earlier;  // id, bytes
  {
    HttpClient c(ServerUrl{"127.0.0.1", port});
    for (int i = 0; i < 3; ++i) {
      const std::string program = square_moves_program(50 + i);
      const json u = upload(c, program);
      ASSERT_TRUE(u.contains("upload_id"));
      earlier.emplace_back(u["upload_id"].get<std::string>(), program);
    }
  }

  // A 48 MB upload, killed as soon as its temporary holds bytes on disk. The rename may win the
  // race between seeing the file and the kill; then the cycle is run again (at most 10 times).
  const std::string big = square_moves_program(3'000'000);
  ASSERT_GT(big.size(), 45u << 20);
  std::vector<fs::path> left;
  for (int cycle = 0; cycle < 10 && left.empty(); ++cycle) {
    if (cycle > 0) {
      port = daemon.start();
      ASSERT_GT(port, 0) << daemon.log();
    }
    std::atomic<bool> answered{false};
    std::thread client([&] {
      HttpClient c(ServerUrl{"127.0.0.1", port});
      (void)c.request("POST", "/api/uploads", big, "text/x-gcode");
      answered = true;
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!answered && !temporary_has_bytes(uploads) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
    daemon.signal(SIGKILL);
    EXPECT_EQ(daemon.wait(), 128 + SIGKILL);
    client.join();
    left = temporaries(uploads);
  }
  ASSERT_EQ(left.size(), 1u) << "no kill landed while the upload's temporary existed";
  EXPECT_GT(fs::file_size(left[0]), 0u);

  port = daemon.start();
  ASSERT_GT(port, 0) << daemon.log();
  EXPECT_TRUE(temporaries(uploads).empty()) << left[0];
  EXPECT_NE(daemon.log().find("bassod: removed 1 upload temporary"), std::string::npos)
      << daemon.log();
  HttpClient c(ServerUrl{"127.0.0.1", port});
  for (const auto& [id, bytes] : earlier) {
    EXPECT_EQ(read_file(uploads / (id + ".nc")), bytes) << id;
    auto r = c.request("POST", "/api/jobs", json{{"upload_id", id}, {"machine", "slow"}}.dump(),
                       "application/json");
    EXPECT_TRUE(r && r->status == 201) << (r ? r->body : r.error().to_string());
  }
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(), 0) << daemon.log();
}

}  // namespace
}  // namespace basso::e2e
