#pragma once
// An in-process bassod on an ephemeral loopback port with a fresh data directory, and a real
// HTTP client talking to it. Waits are on the daemon's events (its EventBus, in process) — a
// condition variable, never a sleep.

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "basso/server/daemon.h"
#include "server/test_util.h"
#include "support/peak_rss.h"

namespace basso::server {
// The daemon's tests talk to it with the CLI's client.
using cli::FormField;
using cli::HttpClient;
using cli::HttpResponse;
using cli::multipart_form;
using cli::ServerUrl;
}  // namespace basso::server

namespace basso::server::test {

inline const char* sim_machine(const char* name, double speedup = 1000.0, bool auto_start = false) {
  static thread_local std::string s;
  s = std::string(R"({"name": ")") + name +
      R"(", "transport": {"kind": "sim", "baud": 0, "sim_speedup": )" + std::to_string(speedup) +
      R"(}, "auto_start": )" + (auto_start ? "true" : "false") + "}";
  return s.c_str();
}

class DaemonFixture : public ::testing::Test {
 protected:
  // Config JSON without machines_dir / data_dir (the fixture sets them).
  void start(const std::string& extra_config = "",
             std::vector<std::pair<std::string, std::string>> machines = {
                 {"router1", sim_machine("router1")}}) {
    for (const auto& [name, text] : machines) dir.write("machines/" + name + ".json", text);
    std::filesystem::create_directories(dir.path() / "machines");
    std::string text = R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
                           "profiles_dir": ")" BASSO_SOURCE_DIR R"(/config/machines",
                           "tools_file": ")" BASSO_SOURCE_DIR
                       R"(/config/tools.json", "workers": 2)" +
                       (extra_config.empty() ? "" : ", " + extra_config) + "}";
    auto c = parse_config(text, dir.path(), "test-bassod.json");
    ASSERT_TRUE(c) << c.error().to_string();
    basso::test::reset_peak_rss();
    config = *c;
    auto d = Daemon::open(config);
    ASSERT_TRUE(d) << d.error().to_string();
    daemon = std::move(*d);
    subscription = daemon->events().subscribe([this](const Event& e) { note(e); });
    auto s = daemon->start();
    ASSERT_TRUE(s) << s.error().to_string();
    client = std::make_unique<HttpClient>(ServerUrl{"127.0.0.1", daemon->port()}, config.api_token);
  }
  void TearDown() override {
    client.reset();
    if (daemon) {
      daemon->events().unsubscribe(subscription);
      daemon->stop();
      basso::test::report_peak_rss();  // the daemon and this test's clients: one process
    }
  }

  HttpResponse call(const std::string& method, const std::string& target,
                    const std::string& body = {}, const std::string& type = {}) {
    auto r = client->request(method, target, body, type);
    EXPECT_TRUE(r) << r.error().to_string();
    return r ? *r : HttpResponse{};
  }
  static nlohmann::json json_of(const HttpResponse& r) {
    return nlohmann::json::parse(r.body, nullptr, false);
  }

  // POST /api/jobs as multipart with a file part and a spec part.
  HttpResponse submit(const std::string& file, const std::string& file_type,
                      const std::string& filename, const std::string& spec) {
    auto [body, type] = multipart_form(
        {{"spec", spec, "", "application/json"}, {"file", file, filename, file_type}});
    return call("POST", "/api/jobs", body, type);
  }

  // Waits until job `id` is in `state` (or any final state) or `limit` passes, on the daemon's
  // job events; then GET /api/jobs/{id}.
  nlohmann::json wait_state(std::int64_t id, const std::string& state,
                            std::chrono::seconds limit = std::chrono::seconds(60)) {
    auto reached = [&](const std::string& s) {
      return s == state || s == "done" || s == "failed" || s == "cancelled" || s == "interrupted";
    };
    nlohmann::json j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
    if (reached(j.value("state", ""))) return j;
    if (!wait_for_event([&] { return states_.count(id) && reached(states_[id]); }, limit)) return j;
    return json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  }
  // Waits until `done()` (evaluated under the event lock after every daemon event: machine,
  // progress and job events alike) is true or `limit` passes; whether it came true.
  bool wait_for_event(const std::function<bool()>& done,
                      std::chrono::milliseconds limit = std::chrono::seconds(60)) {
    std::unique_lock lock(events_mutex_);
    return events_cv_.wait_for(lock, limit, done);
  }
  // Waits until job `id` is no longer in state `from` (or `limit` passes); GET /api/jobs/{id}.
  nlohmann::json wait_leaves(std::int64_t id, const std::string& from,
                             std::chrono::seconds limit = std::chrono::seconds(60)) {
    nlohmann::json j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
    if (j.value("state", "") != from) return j;
    wait_for_event([&] { return states_.count(id) && states_[id] != from; }, limit);
    return json_of(call("GET", "/api/jobs/" + std::to_string(id)));
  }
  // Waits until a progress event reports at least `lines` acknowledged lines of job `id`.
  bool wait_acked(std::int64_t id, std::int64_t lines) {
    return wait_for_event([&] { return acked_.count(id) && acked_[id] >= lines; });
  }
  // Waits for `count` more events of `type` ("job", "progress", "machine") than seen so far:
  // while a job streams, progress and machine events come about every 250 ms of the daemon's clock.
  bool wait_events(const std::string& type, int count,
                   std::chrono::milliseconds limit = std::chrono::seconds(60)) {
    int target = 0;
    {
      std::lock_guard lock(events_mutex_);
      target = seen_[type] + count;
    }
    return wait_for_event([&] { return seen_[type] >= target; }, limit);
  }
  // Waits until `machine` streams no job (its runner publishes a machine event when it lets go).
  bool wait_machine_free(const std::string& machine) {
    return wait_for_event([&] { return !daemon->jobs().machine_current_job(machine).has_value(); });
  }

  TempDir dir;
  DaemonConfig config;
  std::unique_ptr<Daemon> daemon;
  std::unique_ptr<HttpClient> client;

 private:
  void note(const Event& e) {
    std::lock_guard lock(events_mutex_);
    ++seen_[e.type];
    if (e.type == "job") {
      auto j = nlohmann::json::parse(e.data, nullptr, false);
      if (j.is_object() && j.contains("id") && j.contains("state"))
        states_[j["id"].get<std::int64_t>()] = j["state"];
    } else if (e.type == "progress") {
      auto j = nlohmann::json::parse(e.data, nullptr, false);
      if (j.is_object() && j.contains("id"))
        acked_[j["id"].get<std::int64_t>()] = j.value("lines_acked", 0);
    }
    events_cv_.notify_all();
  }

  std::uint64_t subscription = 0;
  std::mutex events_mutex_;
  std::condition_variable events_cv_;
  std::map<std::int64_t, std::string> states_;  // latest state per job, from the job events
  std::map<std::int64_t, std::int64_t> acked_;  // latest lines_acked per job, from progress events
  std::map<std::string, int> seen_;             // events seen per type
};

// A short GRBL-friendly program: a square pocket outline at two depths.
inline std::string square_program(int repeats = 2) {
  std::string p = "(square)\nG21 G90\nM3 S10000\nG0 Z5\nG0 X0 Y0\n";
  for (int i = 1; i <= repeats; ++i) {
    p += "G1 Z-" + std::to_string(i * 0.5).substr(0, 4) + " F300\n";
    p += "G1 X20 F1200\nY20\nX0\nY0\n";
  }
  p += "G0 Z5\nM5\n";
  return p;
}

}  // namespace basso::server::test
