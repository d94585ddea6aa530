#pragma once
// An in-process bassod on an ephemeral loopback port with a fresh data directory, and a real
// HTTP client talking to it.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "basso/server/daemon.h"
#include "basso/cli/http_client.h"
#include "server/test_util.h"

namespace basso::server {
// The daemon's tests talk to it with the CLI's client.
using cli::HttpClient;
using cli::HttpResponse;
using cli::ServerUrl;
using cli::FormField;
using cli::multipart_form;
}  // namespace basso::server

namespace basso::server::test {

inline const char* sim_machine(const char* name, double speedup = 1000.0, bool auto_start = false) {
  static thread_local std::string s;
  s = std::string(R"({"name": ")") + name + R"(", "transport": {"kind": "sim", "baud": 0, "sim_speedup": )" +
      std::to_string(speedup) + R"(}, "auto_start": )" + (auto_start ? "true" : "false") + "}";
  return s.c_str();
}

class DaemonFixture : public ::testing::Test {
 protected:
  // Config JSON without machines_dir / data_dir (the fixture sets them).
  void start(const std::string& extra_config = "", std::vector<std::pair<std::string, std::string>> machines = {
                                                       {"router1", sim_machine("router1")}}) {
    for (const auto& [name, text] : machines) dir.write("machines/" + name + ".json", text);
    std::filesystem::create_directories(dir.path() / "machines");
    std::string text = R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
                           "profiles_dir": ")" BASSO_SOURCE_DIR R"(/config/machines",
                           "tools_file": ")" BASSO_SOURCE_DIR R"(/config/tools.json", "workers": 2)" +
                       (extra_config.empty() ? "" : ", " + extra_config) + "}";
    auto c = parse_config(text, dir.path(), "test-bassod.json");
    ASSERT_TRUE(c) << c.error().to_string();
    config = *c;
    auto d = Daemon::open(config);
    ASSERT_TRUE(d) << d.error().to_string();
    daemon = std::move(*d);
    auto s = daemon->start();
    ASSERT_TRUE(s) << s.error().to_string();
    client = std::make_unique<HttpClient>(ServerUrl{"127.0.0.1", daemon->port()}, config.api_token);
  }
  void TearDown() override {
    client.reset();
    if (daemon) daemon->stop();
  }

  HttpResponse call(const std::string& method, const std::string& target, const std::string& body = {},
                    const std::string& type = {}) {
    auto r = client->request(method, target, body, type);
    EXPECT_TRUE(r) << r.error().to_string();
    return r ? *r : HttpResponse{};
  }
  static nlohmann::json json_of(const HttpResponse& r) { return nlohmann::json::parse(r.body, nullptr, false); }

  // POST /api/jobs as multipart with a file part and a spec part.
  HttpResponse submit(const std::string& file, const std::string& file_type, const std::string& filename,
                      const std::string& spec) {
    auto [body, type] = multipart_form({{"spec", spec, "", "application/json"}, {"file", file, filename, file_type}});
    return call("POST", "/api/jobs", body, type);
  }

  // Polls GET /api/jobs/{id} until its state is `state` (or any terminal state) or 60 s pass.
  nlohmann::json wait_state(std::int64_t id, const std::string& state, std::chrono::seconds limit = std::chrono::seconds(60)) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    nlohmann::json j;
    while (std::chrono::steady_clock::now() < deadline) {
      j = json_of(call("GET", "/api/jobs/" + std::to_string(id)));
      const std::string s = j.value("state", "");
      if (s == state || s == "done" || s == "failed" || s == "cancelled" || s == "interrupted") return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return j;
  }

  TempDir dir;
  DaemonConfig config;
  std::unique_ptr<Daemon> daemon;
  std::unique_ptr<HttpClient> client;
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
