#pragma once
// The scale-out fixture (docs/scale-out.md): a real PostgreSQL from support/pg_server.h (one
// server per test binary, a fresh database per test), bassod nodes each with its own config,
// log and simulated machine <name>-router, one shared data directory for uploads and artifacts.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "basso/server/job_store.h"
#include "e2e/daemon_api.h"
#include "e2e/daemon_process.h"
#include "server/test_util.h"
#include "support/pg_server.h"

namespace basso::e2e {

using cli::HttpClient;
using cli::ServerUrl;
using nlohmann::json;

class ScaleOut : public ::testing::Test {
 public:
  void SetUp() override {
    std::string error;
    auto& pg = test::shared_pg_server(error);
    ASSERT_TRUE(error.empty()) << "cannot start PostgreSQL: " << error;
    url = pg.create_database();
    ASSERT_FALSE(url.empty()) << "cannot create a database";
    std::filesystem::create_directories(dir.path() / "data");
  }
  // Node `name`: its own folder (config, log, machines), the shared data directory.
  // `machine`: the transport of its machine <name>-router (a fast simulated GRBL by default).
  DaemonProcess& node(const std::string& name, int workers,
                      const std::string& machine = R"({"kind": "sim", "sim_speedup": 50})",
                      int lease_ms = 1500) {
    const auto home = dir.path() / name;
    dir.write(name + "/machines/" + name + "-router.json",
              R"({"name": ")" + name + R"(-router", "transport": )" + machine + "}");
    const auto config = dir.write(
        name + "/bassod.json",
        R"({"listen": "127.0.0.1:0", "data_dir": "../data", "machines_dir": "machines", "profiles_dir": ")" BASSO_SOURCE_DIR
        R"(/config/machines", "tools_file": ")" BASSO_SOURCE_DIR
        R"(/config/tools.json", "workers": )" +
            std::to_string(workers) + R"(, "node_name": ")" + name +
            R"(", "limits": {"max_queued_jobs": 1000},
            "store": {"kind": "postgres", "url": ")" +
            url + R"(", "lease_ms": )" + std::to_string(lease_ms) + "}}");
    nodes.push_back(std::make_unique<DaemonProcess>(config, home));
    return *nodes.back();
  }
  std::unique_ptr<server::JobStore> inspect() {
    auto s = server::open_postgres(url, "inspector");
    EXPECT_TRUE(s) << s.error().to_string();
    return s ? std::move(*s) : nullptr;
  }

  server::test::TempDir dir;
  std::string url;
  std::vector<std::unique_ptr<DaemonProcess>> nodes;
};

// A tiny G-code program, different per i.
inline std::string tiny_program(int i) {
  return "G21 G90\nG0 Z5\nG0 X" + std::to_string(i % 50) +
         " Y0\nG1 Z-0.5 F300\nG1 X10 Y10 F600\nG0 Z5\n";
}

}  // namespace basso::e2e
