// Several bassod processes on one PostgreSQL (docs/scale-out.md): a real server from
// support/pg_server.h, each node its own config and machines, one shared data directory for
// uploads and artifacts. Checks every job is generated exactly once across nodes and that a
// node SIGKILLed while generating loses its lease to another node, which finishes the job.
#include <gtest/gtest.h>

#include <map>

#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "basso/server/job_store.h"
#include "e2e/daemon_process.h"
#include "server/test_util.h"
#include "support/pg_server.h"

namespace basso::e2e {
namespace {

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
  DaemonProcess& node(const std::string& name, int workers) {
    const auto home = dir.path() / name;
    dir.write(
        name + "/machines/" + name + "-router.json",
        R"({"name": ")" + name + R"(-router", "transport": {"kind": "sim", "sim_speedup": 50}})");
    const auto config = dir.write(
        name + "/bassod.json",
        R"({"listen": "127.0.0.1:0", "data_dir": "../data", "machines_dir": "machines", "profiles_dir": ")" BASSO_SOURCE_DIR
        R"(/config/machines", "tools_file": ")" BASSO_SOURCE_DIR
        R"(/config/tools.json", "workers": )" +
            std::to_string(workers) + R"(, "node_name": ")" + name +
            R"(", "limits": {"max_queued_jobs": 1000},
            "store": {"kind": "postgres", "url": ")" +
            url + R"(", "lease_ms": 1500}})");
    nodes.push_back(std::make_unique<DaemonProcess>(config, home));
    return *nodes.back();
  }
  static std::int64_t submit(HttpClient& c, const std::string& file, const std::string& type,
                             const std::string& spec) {
    auto [body, ctype] =
        cli::multipart_form({{"spec", spec, "", "application/json"}, {"file", file, "in", type}});
    auto r = c.request("POST", "/api/jobs", body, ctype);
    EXPECT_TRUE(r && r->status == 201) << (r ? r->body : r.error().to_string());
    return r && r->status == 201 ? json::parse(r->body)["id"].get<std::int64_t>() : 0;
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

std::string tiny_program(int i) {
  return "G21 G90\nG0 Z5\nG0 X" + std::to_string(i % 50) +
         " Y0\nG1 Z-0.5 F300\nG1 X10 Y10 F600\nG0 Z5\n";
}

void expect_each_generated_once(server::JobStore& s, const std::vector<std::int64_t>& ids,
                                std::map<std::string, int>& by_node) {
  for (auto id : ids) {
    int claims = 0, generated = 0;
    for (const auto& t : s.transitions(id)) {
      if (t.to == "generating") {
        ++claims;
        by_node[t.reason]++;
      }
      if (t.to == "ready") ++generated;
    }
    EXPECT_EQ(claims, 1) << "job " << id;
    EXPECT_EQ(generated, 1) << "job " << id;
  }
}

void scale_out_run(std::vector<DaemonProcess*> procs, std::vector<int> ports, int jobs,
                   std::unique_ptr<server::JobStore> store) {
  std::vector<HttpClient> clients;
  for (int p : ports) clients.emplace_back(ServerUrl{"127.0.0.1", p});
  std::vector<std::int64_t> ids;
  for (int i = 0; i < jobs; ++i) {  // round robin over the nodes
    const auto id = ScaleOut::submit(clients[i % clients.size()], tiny_program(i), "text/x-gcode",
                                     R"({"dry_run": true, "name": "tiny"})");
    ASSERT_GT(id, 0);
    ids.push_back(id);
  }
  for (int i = 0; i < 1200 && store->count_by_state()[server::JobState::ready] < jobs; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  auto counts = store->count_by_state();
  ASSERT_EQ(counts[server::JobState::ready], jobs) << procs[0]->log();
  // Any node's API shows every job.
  auto listed = clients.back().request("GET", "/api/jobs?limit=1000");
  ASSERT_TRUE(listed);
  EXPECT_EQ(json::parse(listed->body)["jobs"].size(), static_cast<std::size_t>(jobs))
      << listed->body.substr(0, 300);
  std::map<std::string, int> by_node;
  expect_each_generated_once(*store, ids, by_node);
  EXPECT_EQ(by_node.size(), procs.size()) << "every node claimed some of the work";
  for (auto* p : procs) {
    p->signal(SIGINT);
    EXPECT_EQ(p->wait(), 0) << p->log();
  }
}

TEST_F(ScaleOut, TwoNodesGenerateEachOf200JobsExactlyOnce) {
  auto& a = node("a", 2);
  auto& b = node("b", 2);
  const int pa = a.start(), pb = b.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  scale_out_run({&a, &b}, {pa, pb}, 200, inspect());
}

TEST_F(ScaleOut, ThreeNodesGenerateEachOf200JobsExactlyOnce) {
  auto& a = node("a", 1);
  auto& b = node("b", 1);
  auto& c = node("c", 1);
  const int pa = a.start(), pb = b.start(), pc = c.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  ASSERT_GT(pc, 0) << c.log();
  scale_out_run({&a, &b, &c}, {pa, pb, pc}, 200, inspect());
}

TEST_F(ScaleOut, NodeKilledWhileGeneratingLosesItsLeaseAndAnotherFinishes) {
  std::ifstream in(BASSO_SOURCE_DIR "/examples/portrait.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Fine enough that generation takes a while (relief + raster + dry run at 0.1 mm).
  const std::string spec =
      R"({"dry_run": true, "bas_relief": {"width_mm": 60, "pitch_mm": 0.1, "depth_mm": 3},
      "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.3}]})";
  auto& a = node("a", 1);
  const int pa = a.start();
  ASSERT_GT(pa, 0) << a.log();
  HttpClient ca(ServerUrl{"127.0.0.1", pa});
  const auto id = submit(ca, png, "image/png", spec);
  ASSERT_GT(id, 0);
  auto store = inspect();
  for (int i = 0; i < 2000 && store->get(id)->state != server::JobState::generating; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(store->get(id)->state, server::JobState::generating);
  a.signal(SIGKILL);
  a.wait();
  auto& b = node("b", 1);  // started only now, so the job was surely a's
  ASSERT_GT(b.start(), 0) << b.log();
  for (int i = 0; i < 1200 && store->get(id)->state != server::JobState::ready; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(store->get(id)->state, server::JobState::ready) << b.log();
  std::vector<std::string> reasons;
  for (const auto& t : store->transitions(id)) reasons.push_back(t.to + ": " + t.reason);
  ASSERT_EQ(reasons.size(), 5u);
  EXPECT_EQ(reasons[1], "generating: claimed by node a");
  EXPECT_EQ(reasons[2], "queued: lease expired: back to the queue");
  EXPECT_EQ(reasons[3], "generating: claimed by node b");
  EXPECT_EQ(reasons[4], "ready: generated");
  EXPECT_TRUE(
      std::filesystem::exists(dir.path() / "data/jobs" / std::to_string(id) / "report.json"));
  b.signal(SIGINT);
  EXPECT_EQ(b.wait(), 0) << b.log();
}

}  // namespace
}  // namespace basso::e2e
