// Crash safety (issue 18): bassod SIGKILLed 100 times at seeded random moments — just after start
// (while recovery and regeneration run), while an image job generates, while a G-code job
// streams to the simulated controller — and restarted on the same data directory each time. After
// every kill: `PRAGMA integrity_check` is ok, every job the daemon accepted (201) is still there,
// recovery does what docs/api.md says (generating → queued and regenerated, streaming | paused →
// interrupted at the stored last acknowledged line, nothing resumed by itself, every other state
// kept), and every artifact is complete or absent (artifact_check.h). Between kills the operator's
// part is played: interrupted streams are retried from the line after the last acknowledged one
// and started again; new jobs are submitted.
//
// BASSO_CRASH_KILLS (default 100) and BASSO_CRASH_SEED (default 18) change the run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "basso/cli/http_client.h"
#include "basso/server/job_store.h"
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
using server::JobState;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

class CrashLoop : public ::testing::Test {
 protected:
  void SetUp() override { config = write_slow_machine_config(dir); }

  // Polls job `id` (every 2 ms, at most 10 s) until `pred` holds; the last state seen.
  template <class Pred>
  json poll(HttpClient& c, std::int64_t id, Pred pred) {
    return poll_job(c, id, pred, std::chrono::seconds(10), std::chrono::milliseconds(2));
  }

  // The operator: keeps one G-code job streaming (retry an interrupted one from the line after
  // its last acknowledged line; a finished one makes way for a new job), and one image job in
  // generation. Returns the stream's job id.
  std::int64_t keep_streaming(HttpClient& c) {
    if (stream_id != 0) {
      const json j = get_job(c, stream_id);
      if (j["state"] == "interrupted") {
        const std::int64_t from = j["last_acked_line"].get<std::int64_t>() + 1;
        const int s =
            post_action(c, stream_id, "retry", R"({"from_line": )" + std::to_string(from) + "}");
        if (s == 200) ++resumes;
        if (s != 200) stream_id = 0;  // past the last line, or a line the preamble cannot make safe
      } else if (j["state"] != "waiting" && j["state"] != "streaming") {
        stream_id = 0;  // done: the next one
      }
    }
    if (stream_id == 0) {
      stream_id = submit_job(c, program, "text/x-gcode", R"({"machine": "slow"})");
      programs[stream_id] = program;
      accepted.insert(stream_id);
      poll(c, stream_id,
           [](const json& j) { return j["state"] != "queued" && j["state"] != "generating"; });
    }
    if (get_job(c, stream_id)["state"] == "waiting") post_action(c, stream_id, "start");
    return stream_id;
  }
  void keep_generating(HttpClient& c) {
    if (image_id != 0) {
      const json j = get_job(c, image_id);
      if (j["state"] == "queued" || j["state"] == "generating") return;
      ++generated;
    }
    image_id = submit_job(c, emblem, "image/png", image_spec);
    accepted.insert(image_id);
  }

  // Between a kill and the restart: the store as the crash left it.
  std::map<std::int64_t, server::Job> snapshot() {
    std::map<std::int64_t, server::Job> out;
    auto store = server::JobStore::open(dir.path() / "data/basso.db");
    EXPECT_TRUE(store) << store.error().to_string();
    if (store)
      for (const auto& j : (*store)->list({.limit = 1 << 30})) out[j.id] = j;
    return out;
  }
  // After the restart, before the operator acts: recovery as documented, artifacts whole.
  void check_recovered(HttpClient& c, const std::map<std::int64_t, server::Job>& before,
                       const std::string& log, int kill) {
    for (const std::int64_t id : accepted) {
      const auto it = before.find(id);
      ASSERT_NE(it, before.end()) << "kill " << kill << ": job " << id << " lost";
      const json j = get_job(c, id);
      const std::string now = j["state"];
      const JobState was = it->second.state;
      const std::string was_s(to_string(was));
      if (was == JobState::streaming || was == JobState::paused) {
        EXPECT_EQ(now, "interrupted") << "kill " << kill << " job " << id;
        EXPECT_EQ(j["last_acked_line"], it->second.last_acked_line) << "kill " << kill;
        EXPECT_NE(
            log.find("recovered job " + std::to_string(id) + ": " + was_s + " -> interrupted"),
            std::string::npos)
            << "kill " << kill;
        ++recovered_streams;
      } else if (was == JobState::generating || was == JobState::queued) {
        // Regenerated (the worker may already be at it or past it).
        EXPECT_TRUE(now == "queued" || now == "generating" || now == "ready" || now == "waiting")
            << "kill " << kill << " job " << id << " " << was_s << " -> " << now;
        if (was == JobState::generating) ++recovered_generations;
      } else if (was == JobState::ready) {  // a kill between generation's last two commits
        EXPECT_EQ(now, "waiting") << "kill " << kill << " job " << id;
        ++recovered_ready;
      } else if (was == JobState::waiting && it->second.start_requested) {
        // Started by the operator before the kill, not yet taken up: the runner takes it now.
        EXPECT_TRUE(now == "waiting" || now == "streaming" || now == "done")
            << "kill " << kill << " job " << id << " -> " << now;
      } else {
        EXPECT_EQ(now, was_s) << "kill " << kill << " job " << id;
      }
      const bool settled = was != JobState::generating && was != JobState::queued;
      const auto problems = job_dir_problems(dir.path() / "data/jobs" / std::to_string(id),
                                             !settled, programs.count(id) ? programs[id] : "");
      EXPECT_TRUE(problems.empty())
          << "kill " << kill << ": " << ::testing::PrintToString(problems);
    }
  }

  server::test::TempDir dir;
  fs::path config;
  const std::string program = square_moves_program(200);
  const std::string emblem = slurp(BASSO_SOURCE_DIR "/examples/emblem.png");
  const std::string image_spec =
      R"({"machine": "slow", "bas_relief": {"width_mm": 40, "pitch_mm": 0.2, "depth_mm": 2},
      "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.5}]})";
  std::set<std::int64_t> accepted;
  std::map<std::int64_t, std::string> programs;  // G-code jobs: what program.nc must equal
  std::int64_t stream_id = 0, image_id = 0;
  int resumes = 0, generated = 0, recovered_streams = 0, recovered_generations = 0,
      recovered_ready = 0;
};

TEST_F(CrashLoop, HundredSigkillsAcrossGeneratingAndStreamingLoseNothing) {
  const int kills = static_cast<int>(env_or("BASSO_CRASH_KILLS", 100));
  std::mt19937_64 rng(env_or("BASSO_CRASH_SEED", 18));
  const fs::path db = dir.path() / "data/basso.db";
  std::map<std::int64_t, server::Job> before;
  int at_start = 0, at_generation = 0, at_stream = 0;
  for (int kill = 0; kill < kills; ++kill) {
    DaemonProcess d(config, dir.path());
    fs::remove(dir.path() / "bassod.log");
    const int port = d.start();
    ASSERT_GT(port, 0) << "kill " << kill << ": " << d.log();
    HttpClient c(ServerUrl{"127.0.0.1", port});
    if (kill > 0) check_recovered(c, before, d.log(), kill);
    if (HasFatalFailure()) return;
    const int phase = static_cast<int>(rng() % 5);
    std::chrono::milliseconds delay{0};
    if (phase == 0) {  // recovery and regeneration at start
      delay = std::chrono::milliseconds(rng() % 40);
      ++at_start;
    } else {
      keep_generating(c);
      const std::int64_t streaming = keep_streaming(c);
      if (phase <= 2) {
        poll(c, image_id, [](const json& j) { return j["state"] != "queued"; });
        delay = std::chrono::milliseconds(rng() % 300);
        ++at_generation;
      } else {
        poll(c, streaming, [](const json& j) { return j["state"] != "waiting"; });
        delay = std::chrono::milliseconds(rng() % 900);
        ++at_stream;
      }
    }
    std::this_thread::sleep_for(delay);
    d.signal(SIGKILL);
    ASSERT_EQ(d.wait(), 128 + SIGKILL) << "kill " << kill;
    ASSERT_EQ(integrity_check(db), "ok") << "kill " << kill;
    before = snapshot();
  }
  // The last restart, checked like the others, then a clean stop.
  DaemonProcess d(config, dir.path());
  fs::remove(dir.path() / "bassod.log");
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  HttpClient c(ServerUrl{"127.0.0.1", port});
  check_recovered(c, before, d.log(), kills);
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0) << d.log();
  EXPECT_EQ(integrity_check(db), "ok");
  std::cout << "[crash loop] " << kills << " SIGKILLs (" << at_start << " at start, "
            << at_generation << " around generation, " << at_stream << " around streaming); "
            << accepted.size() << " jobs, " << recovered_generations
            << " recovered from generating, " << recovered_streams << " from streaming/paused, "
            << recovered_ready << " from ready, " << resumes << " resumes from a line, "
            << generated << " image jobs generated through\n";
  // The seeded moments must have hit both kinds of work, or the run proved little.
  EXPECT_GT(recovered_generations, 0);
  EXPECT_GT(recovered_streams, 0);
}

}  // namespace
}  // namespace basso::e2e
