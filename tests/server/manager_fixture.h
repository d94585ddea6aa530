#pragma once
// A JobManager without HTTP: a real store (SQLite in a temp dir), the real pipeline and the real
// simulated machine "router1" (1000x), with the injected seams — a ManualClock that moves only
// when told and a recording event sink (EventLog) that tests wait on with a condition variable.

#include <gtest/gtest.h>

#include <condition_variable>
#include <fstream>
#include <mutex>
#include <variant>

#include "basso/server/job_manager.h"
#include "server/daemon_fixture.h"

namespace basso::server::test {

using namespace std::chrono_literals;

// Records every event; waits for one that matches.
class EventLog {
 public:
  JobEventSink sink() {
    return [this](const JobEvent& e) {
      std::lock_guard lock(mutex_);
      events_.push_back(e);
      changed_.notify_all();
    };
  }
  // The job as the first JobChanged that shows it in `state` (or a final state) said; bounded.
  std::optional<Job> wait_state(std::int64_t id, JobState state) {
    std::unique_lock lock(mutex_);
    std::optional<Job> found;
    changed_.wait_for(lock, 60s, [&] {
      for (const auto& e : events_)
        if (auto c = std::get_if<JobChanged>(&e);
            c && c->job.id == id && (c->job.state == state || is_terminal(c->job.state)))
          found = c->job;
      return found.has_value();
    });
    return found;
  }
  template <class T>
  std::vector<T> all() const {
    std::lock_guard lock(mutex_);
    std::vector<T> out;
    for (const auto& e : events_)
      if (auto t = std::get_if<T>(&e)) out.push_back(*t);
    return out;
  }
  std::vector<JobState> states_of(std::int64_t id) const {
    std::vector<JobState> out;
    for (const auto& c : all<JobChanged>())
      if (c.job.id == id && (out.empty() || out.back() != c.job.state)) out.push_back(c.job.state);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<JobEvent> events_;
};

class JobManagerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("machines/router1.json", test::sim_machine("router1", 1000.0));
    auto c =
        parse_config(R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
                              "profiles_dir": ")" BASSO_SOURCE_DIR R"(/config/machines",
                              "tools_file": ")" BASSO_SOURCE_DIR
                     R"(/config/tools.json", "workers": 1})",
                     dir.path(), "test.json");
    ASSERT_TRUE(c);
    config = *c;
    std::filesystem::create_directories(config.data_dir / "uploads");
    auto s = JobStore::open(config.data_dir / "basso.db");
    ASSERT_TRUE(s) << s.error().to_string();
    store = std::move(*s);
    jobs = std::make_unique<JobManager>(config, *store, pipeline, make_machine_link, log.sink(),
                                        metrics, clock);
    ASSERT_TRUE(jobs->start());
  }
  void TearDown() override {
    if (jobs) jobs->shutdown();
  }
  // A G-code job for router1 (or a dry run), its program stored as an upload would be.
  std::int64_t submit_program(const std::string& program, bool dry_run = false) {
    const std::string name = "uploads/p" + std::to_string(++uploads) + ".nc";
    std::ofstream(config.data_dir / name) << program;
    auto job =
        jobs->submit({InputKind::gcode, name, "{}", "p.nc", dry_run ? "" : "router1", dry_run});
    EXPECT_TRUE(job) << job.error().to_string();
    return job ? job->id : 0;
  }
  std::vector<std::string> executed() const { return jobs->link("router1")->executed_lines(); }

  test::TempDir dir;
  DaemonConfig config;
  std::unique_ptr<JobStore> store;
  LibraryPipeline pipeline;
  Metrics metrics;
  ManualClock clock;
  EventLog log;
  std::unique_ptr<JobManager> jobs;
  int uploads = 0;
};

}  // namespace basso::server::test
