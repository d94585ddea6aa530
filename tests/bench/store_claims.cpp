// Generation claims per second (job_store.h): `nodes` workers, each its own store (PostgreSQL:
// its own connection, as separate bassod nodes) claim and finish queued jobs until none is left.
// SQLite, one node, is the single-box baseline. PostgreSQL is a real server started here
// (tests/support/pg_server.h). Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <thread>

#include "basso/server/job_store.h"
#include "support/pg_server.h"
#include "support/temp_dir.h"

namespace {

using namespace basso::server;

constexpr int jobs_per_run = 300;

void fill(JobStore& s) {
  for (int i = 0; i < jobs_per_run; ++i) {
    Job j;
    j.name = "tiny";
    j.input_file = "uploads/x.nc";
    j.spec_json = "{}";
    j.dry_run = true;
    (void)s.create(j, "submitted");
  }
}

void drain(std::vector<JobStore*> stores) {
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < stores.size(); ++w)
    threads.emplace_back([&, w] {
      std::string node = "n";  // (not "n" + ...: GCC 12 -Wrestrict false positive)
      node += std::to_string(w);
      for (;;) {
        auto c = stores[w]->claim_generation(node, 60'000);
        if (!c || !*c) return;
        (void)stores[w]->finish_generation((*c)->id, node, JobState::ready, "generated");
      }
    });
  for (auto& t : threads) t.join();
}

void BM_PostgresClaims(benchmark::State& state) {
  std::string error;
  auto& pg = basso::test::shared_pg_server(error);
  if (!error.empty()) return state.SkipWithError(error.c_str());
  const std::string url = pg.create_database();
  std::vector<std::unique_ptr<JobStore>> stores;
  for (int n = 0; n < state.range(0); ++n) {
    std::string node = "n";
    node += std::to_string(n);
    stores.push_back(std::move(*open_postgres(url, node)));
  }
  std::vector<JobStore*> raw;
  for (auto& s : stores) raw.push_back(s.get());
  for (auto _ : state) {
    state.PauseTiming();
    fill(*stores[0]);
    state.ResumeTiming();
    drain(raw);
  }
  state.SetItemsProcessed(state.iterations() * jobs_per_run);
}
BENCHMARK(BM_PostgresClaims)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

void BM_SqliteClaims(benchmark::State& state) {
  basso::test::TempDir dir;
  auto store = JobStore::open(dir.path() / "basso.db");
  for (auto _ : state) {
    state.PauseTiming();
    fill(**store);
    state.ResumeTiming();
    drain({store->get()});
  }
  state.SetItemsProcessed(state.iterations() * jobs_per_run);
}
BENCHMARK(BM_SqliteClaims)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
