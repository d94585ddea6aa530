// Scale-out end to end (docs/scale-out.md), real bassod processes over HTTP:
// - BM_DryRunJobsPerSecond/<nodes>: 60 tiny G-code dry-run jobs submitted round robin to
//   `nodes` bassod processes on one PostgreSQL (started here, tests/support/pg_server.h), timed
//   from the first submit until the store counts all ready; nodes = 0 is the single-box SQLite
//   daemon, the baseline.
// - BM_PauseAcrossNodes/1: a job streams on node a's simulated machine; node b is asked to pause
//   it (a command for a, carried out by a) and to resume it, by turns; the time of each POST is
//   one sample, so median_ms is the end-to-end latency of an operator action across nodes.
//   /0 asks node a itself (no command): the same action's latency on its own node.
// Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "basso/cli/http_client.h"
#include "basso/server/job_store.h"
#include "e2e/daemon_process.h"
#include "support/pg_server.h"
#include "support/temp_dir.h"

namespace {

using basso::cli::HttpClient;
using basso::cli::ServerUrl;
using basso::e2e::DaemonProcess;
using nlohmann::json;

constexpr int jobs_per_run = 60;

struct Node {
  std::unique_ptr<DaemonProcess> process;
  int port = -1;
};

// Node `name` in `dir` (shared data directory ../data); `url` "" = SQLite.
Node start_node(basso::test::TempDir& dir, const std::string& name, const std::string& url,
                const std::string& machine) {
  dir.write(name + "/machines/" + name + "-router.json",
            R"({"name": ")" + name + R"(-router", "transport": )" + machine + "}");
  const std::string store =
      url.empty() ? "" : R"(, "store": {"kind": "postgres", "url": ")" + url + R"("})";
  const auto config =
      dir.write(name + "/bassod.json",
                R"({"listen": "127.0.0.1:0", "data_dir": "../data", "machines_dir": "machines",
      "profiles_dir": ")" BASSO_SOURCE_DIR R"(/config/machines", "workers": 1, "node_name": ")" +
                    name + R"(", "limits": {"max_queued_jobs": 100000})" + store + "}");
  Node n{std::make_unique<DaemonProcess>(config, dir.path() / name)};
  n.port = n.process->start();
  return n;
}

std::int64_t submit(HttpClient& c, const std::string& program, const std::string& spec) {
  auto [body, type] = basso::cli::multipart_form(
      {{"spec", spec, "", "application/json"}, {"file", program, "in.nc", "text/x-gcode"}});
  auto r = c.request("POST", "/api/jobs", body, type);
  return r && r->status == 201 ? json::parse(r->body)["id"].get<std::int64_t>() : 0;
}

void BM_DryRunJobsPerSecond(benchmark::State& state) {
  basso::test::TempDir dir;
  std::string url;
  if (state.range(0) > 0) {
    std::string error;
    auto& pg = basso::test::shared_pg_server(error);
    if (!error.empty()) return state.SkipWithError(error.c_str());
    url = pg.create_database();
  }
  std::vector<Node> nodes;
  std::vector<HttpClient> clients;
  for (int n = 0; n < std::max<int>(1, static_cast<int>(state.range(0))); ++n) {
    nodes.push_back(start_node(dir, "n" + std::to_string(n), url, R"({"kind": "sim"})"));
    if (nodes.back().port <= 0) return state.SkipWithError("a node did not start");
    clients.emplace_back(ServerUrl{"127.0.0.1", nodes.back().port});
  }
  const std::string program = "G21 G90\nG0 Z5\nG1 Z-0.5 F300\nG1 X10 Y10 F600\nG0 Z5\n";
  int total = 0;
  for (auto _ : state) {
    for (int i = 0; i < jobs_per_run; ++i)
      if (!submit(clients[i % clients.size()], program, R"({"dry_run": true})"))
        return state.SkipWithError("a submit failed");
    total += jobs_per_run;
    for (;;) {  // all ready: GET /api/jobs?state=ready counts them on any node
      auto r = clients[0].request("GET", "/api/jobs?state=ready&limit=1000&offset=" +
                                             std::to_string(std::max(0, total - 1000)));
      if (r && json::parse(r->body)["jobs"].size() +
                       static_cast<std::size_t>(std::max(0, total - 1000)) >=
                   static_cast<std::size_t>(total))
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  state.SetItemsProcessed(total);
  for (auto& n : nodes) {
    n.process->signal(SIGINT);
    n.process->wait();
  }
}
BENCHMARK(BM_DryRunJobsPerSecond)
    ->Arg(0)
    ->Arg(1)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

void BM_PauseAcrossNodes(benchmark::State& state) {
  std::string error;
  auto& pg = basso::test::shared_pg_server(error);
  if (!error.empty()) return state.SkipWithError(error.c_str());
  basso::test::TempDir dir;
  const std::string url = pg.create_database();
  auto a = start_node(dir, "a", url, R"({"kind": "sim", "baud": 0, "sim_speedup": 20})");
  auto b = start_node(dir, "b", url, R"({"kind": "sim"})");
  if (a.port <= 0 || b.port <= 0) return state.SkipWithError("a node did not start");
  HttpClient ca(ServerUrl{"127.0.0.1", a.port}), cb(ServerUrl{"127.0.0.1", b.port});
  // Submitted on the machine's node; every action below goes to b, the other node.
  const auto id = submit(ca, basso::e2e::square_moves_program(20000), R"({"machine": "a-router"})");
  const std::string job = "/api/jobs/" + std::to_string(id);
  for (int i = 0; i < 1000; ++i) {  // generated, then started through b (a command for a)
    auto r = cb.request("GET", job);
    if (r && json::parse(r->body)["state"] == "waiting") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  auto started = cb.request("POST", job + "/start", "{}", "application/json");
  if (!started || started->status != 200) return state.SkipWithError("start failed");
  for (int i = 0; i < 1000; ++i) {
    auto r = cb.request("GET", job);
    if (r && json::parse(r->body)["state"] == "streaming") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  HttpClient& asked = state.range(0) ? cb : ca;  // 1: across nodes; 0: the owner itself
  bool pause = true;
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = asked.request("POST", job + (pause ? "/pause" : "/resume"), "{}", "application/json");
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!r || r->status != 200) return state.SkipWithError("an action failed");
    pause = !pause;
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["max_ms"] = ms.back();
  (void)cb.request("POST", job + "/cancel", "{}", "application/json");
  for (auto* n : {&a, &b}) {
    n->process->signal(SIGINT);
    n->process->wait();
  }
}
BENCHMARK(BM_PauseAcrossNodes)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(20)
    ->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
