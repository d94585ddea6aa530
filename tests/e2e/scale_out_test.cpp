// Several bassod processes on one PostgreSQL (docs/scale-out.md): a real server from
// support/pg_server.h, each node its own config and machines, one shared data directory for
// uploads and artifacts. Checks every job is generated exactly once across nodes and that a
// node SIGKILLed while generating loses its lease to another node, which finishes the job.
#include <gtest/gtest.h>

#include <map>

#include <nlohmann/json.hpp>

#include "e2e/scale_out_fixture.h"

namespace basso::e2e {
namespace {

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

void scale_out_run(const std::vector<DaemonProcess*>& procs, const std::vector<int>& ports,
                   int jobs, std::unique_ptr<server::JobStore> store) {
  std::vector<HttpClient> clients;
  clients.reserve(ports.size());
  for (int p : ports) clients.emplace_back(ServerUrl{"127.0.0.1", p});
  std::vector<std::int64_t> ids;
  for (int i = 0; i < jobs; ++i) {  // round robin over the nodes
    const auto id = submit_job(clients[i % clients.size()], tiny_program(i), "text/x-gcode",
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
  const auto id = submit_job(ca, png, "image/png", spec);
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
