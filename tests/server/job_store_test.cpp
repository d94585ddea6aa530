#include "basso/server/job_store.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>

#include "server/test_util.h"
#include "support/pg_server.h"

namespace basso::server {
namespace {

using test::TempDir;

Job sample(const std::string& machine = "router1") {
  Job j;
  j.name = "lion";
  j.machine = machine;
  j.input_file = "uploads/1.png";
  j.spec_json = "{}";
  return j;
}

TEST(JobState, TransitionTableFollowsTheLifecycle) {
  using S = JobState;
  EXPECT_TRUE(allowed_transition(S::queued, S::generating));
  EXPECT_TRUE(allowed_transition(S::generating, S::ready));
  EXPECT_TRUE(allowed_transition(S::ready, S::waiting));
  EXPECT_TRUE(allowed_transition(S::waiting, S::streaming));
  EXPECT_TRUE(allowed_transition(S::streaming, S::paused));
  EXPECT_TRUE(allowed_transition(S::paused, S::streaming));
  EXPECT_TRUE(allowed_transition(S::streaming, S::done));
  EXPECT_TRUE(allowed_transition(S::interrupted, S::waiting));
  EXPECT_FALSE(allowed_transition(S::queued, S::streaming));
  EXPECT_FALSE(allowed_transition(S::done, S::streaming));
  EXPECT_FALSE(allowed_transition(S::waiting, S::paused));
  for (int i = 0; i < job_state_count; ++i) {
    auto s = static_cast<S>(i);
    EXPECT_EQ(job_state_from(to_string(s)), s);
  }
  EXPECT_EQ(action_refusal(JobAction::pause, S::waiting, false),
            "cannot pause a job that is waiting (only streaming jobs)");
  EXPECT_TRUE(action_refusal(JobAction::pause, S::streaming, false).empty());
  EXPECT_FALSE(action_refusal(JobAction::start, S::waiting, true).empty());
  EXPECT_FALSE(action_refusal(JobAction::remove, S::streaming, false).empty());
}

// The store suite runs against both backends (job_store.h): SQLite in a temp directory and a
// fresh database on a real PostgreSQL server (support/pg_server.h).
struct SqliteBackend {
  TempDir dir;
  static constexpr bool several_nodes = false;  // one process, one store object
  std::string setup() { return {}; }
  Result<std::unique_ptr<JobStore>> open(const std::string&) {
    return JobStore::open(dir.path() / "jobs.db");
  }
};

struct PostgresBackend {
  std::string url;
  static constexpr bool several_nodes = true;  // each open() is another node's connection
  std::string setup() {
    std::string error;
    auto& pg = basso::test::shared_pg_server(error);
    if (!error.empty()) return "cannot start PostgreSQL: " + error;
    url = pg.create_database();
    return url.empty() ? "cannot create a database" : "";
  }
  Result<std::unique_ptr<JobStore>> open(const std::string& node) {
    return open_postgres(url, node);
  }
};

template <class Backend>
class StoreSuite : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = backend.setup();
    ASSERT_TRUE(why.empty()) << why;
    auto s = backend.open("n1");
    ASSERT_TRUE(s) << s.error().to_string();
    store = std::move(*s);
  }
  // Another node on the same store (PostgreSQL), or the same store (SQLite: one node).
  JobStore& peer(const std::string& node) {
    if constexpr (!Backend::several_nodes) return *store;
    auto s = backend.open(node);
    EXPECT_TRUE(s) << s.error().to_string();
    peers.push_back(std::move(*s));
    return *peers.back();
  }
  Backend backend;
  std::unique_ptr<JobStore> store;
  std::vector<std::unique_ptr<JobStore>> peers;
};

using Backends = ::testing::Types<SqliteBackend, PostgresBackend>;
class BackendNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return std::is_same_v<T, SqliteBackend> ? "sqlite" : "postgres";
  }
};
TYPED_TEST_SUITE(StoreSuite, Backends, BackendNames);

TYPED_TEST(StoreSuite, CreateTransitionAndReopenKeepsEverything) {
  std::int64_t id = 0;
  {
    auto& s = *this->store;
    auto job = s.create(sample(), "uploaded");
    ASSERT_TRUE(job);
    id = job->id;
    EXPECT_GT(id, 0);
    ASSERT_TRUE(s.transition(id, JobState::generating, "worker"));
    auto r = s.transition(id, JobState::ready, "generated", [](Job& j) {
      j.lines_total = 120;
      j.stage_timings = {{"relief", 0.25}, {"toolpath", 0.5}};
      j.warnings = {"tool deeper than relief"};
      j.estimated_seconds = 12.625;
    });
    ASSERT_TRUE(r);
    EXPECT_EQ(r->state, JobState::ready);
    this->store.reset();
  }
  auto reopened = this->backend.open("n1");
  ASSERT_TRUE(reopened);
  auto job = (*reopened)->get(id);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->state, JobState::ready);
  EXPECT_EQ(job->lines_total, 120);
  EXPECT_EQ(job->estimated_seconds, 12.625);
  ASSERT_EQ(job->stage_timings.size(), 2u);
  EXPECT_EQ(job->stage_timings[1].stage, "toolpath");
  EXPECT_EQ(job->warnings.at(0), "tool deeper than relief");
  auto ts = (*reopened)->transitions(id);
  ASSERT_EQ(ts.size(), 3u);
  EXPECT_EQ(ts[0].from, "");
  EXPECT_EQ(ts[0].to, "queued");
  EXPECT_EQ(ts[2].reason, "generated");
}

TYPED_TEST(StoreSuite, RefusesTransitionsTheLifecycleDoesNotAllow) {
  auto& s = *this->store;
  auto job = s.create(sample(), "uploaded");
  ASSERT_TRUE(job);
  auto r = s.transition(job->id, JobState::streaming, "bad");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::conflict);
  EXPECT_EQ(s.get(job->id)->state, JobState::queued);
  auto missing = s.transition(9999, JobState::generating, "x");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::not_found);
  auto from = s.transition_from(job->id, {JobState::waiting}, JobState::cancelled, "x");
  EXPECT_FALSE(from);
  auto refused = s.update_if(
      job->id, [](const Job&) { return std::string("busy"); }, [](Job& j) { j.name = "x"; });
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "busy");
  EXPECT_EQ(s.get(job->id)->name, "lion");
  Error e{ErrorCode::invalid_spec, "bad depth"};
  e.field = "relief.depth_mm";
  ASSERT_TRUE(s.transition(job->id, JobState::generating, "w"));
  ASSERT_TRUE(s.transition(job->id, JobState::failed, "f", [&](Job& j) { j.error = e; }));
  auto failed = s.get(job->id);
  ASSERT_TRUE(failed->error);
  EXPECT_EQ(failed->error->code, ErrorCode::invalid_spec);
  EXPECT_EQ(failed->error->field, "relief.depth_mm");
  EXPECT_GT(failed->finished_ms, 0);
}

TYPED_TEST(StoreSuite, ListFiltersNewestFirstWithPaging) {
  auto& s = *this->store;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(s.create(sample(i % 2 ? "a" : "b"), "x"));
  auto all = s.list({});
  ASSERT_EQ(all.size(), 5u);
  EXPECT_GT(all[0].id, all[4].id);
  auto a = s.list({.machine = "a"});
  EXPECT_EQ(a.size(), 2u);
  auto page = s.list({.limit = 2, .offset = 1});
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].id, all[1].id);
  ASSERT_TRUE(s.transition(all[0].id, JobState::cancelled, "x"));
  EXPECT_EQ(s.list({.state = JobState::cancelled}).size(), 1u);
  EXPECT_EQ(s.count_live(), 4);
  EXPECT_EQ(s.count_by_state()[JobState::queued], 4);
  auto refused = s.remove(all[1].id, [](const Job&) { return std::string("no"); });
  EXPECT_FALSE(refused);
  EXPECT_TRUE(s.get(all[1].id));
  ASSERT_TRUE(s.remove(all[0].id));
  EXPECT_FALSE(s.get(all[0].id));
  EXPECT_TRUE(s.transitions(all[0].id).empty());
}

TYPED_TEST(StoreSuite, RecoveryRegeneratesAndInterrupts) {
  auto& s = *this->store;
  ASSERT_TRUE(s.join({"router1"}));
  auto gen = s.create(sample(), "x");
  auto claimed = s.claim_generation("n1", 60'000);
  ASSERT_TRUE(claimed && *claimed);
  EXPECT_EQ((*claimed)->id, gen->id);
  auto str = s.create(sample(), "x");
  for (auto to : {JobState::generating, JobState::ready, JobState::waiting, JobState::streaming})
    ASSERT_TRUE(s.transition(str->id, to, "w"));
  ASSERT_TRUE(s.update(str->id, [](Job& j) { j.lines_acked = 42; }));
  auto rec = s.recover();
  ASSERT_TRUE(rec) << rec.error().to_string();
  ASSERT_EQ(rec->size(), 2u);
  EXPECT_EQ(s.get(gen->id)->state, JobState::queued);
  auto interrupted = s.get(str->id);
  EXPECT_EQ(interrupted->state, JobState::interrupted);
  EXPECT_EQ(interrupted->lines_acked, 42);
  ASSERT_TRUE(interrupted->error);
  EXPECT_NE(interrupted->error->message.find("line 42"), std::string::npos);
}

TYPED_TEST(StoreSuite, UploadsRoundTrip) {
  auto& s = *this->store;
  ASSERT_TRUE(s.add_upload({"abc123", "uploads/abc123.png", InputKind::image, ".png", 10}));
  auto u = s.find_upload("abc123");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->path, "uploads/abc123.png");
  EXPECT_EQ(u->bytes, 10);
  EXPECT_FALSE(s.find_upload("../etc"));
}

TYPED_TEST(StoreSuite, ClaimsTheOldestQueuedJobUnderALease) {
  auto& s = *this->store;
  auto first = s.create(sample(), "x");
  auto second = s.create(sample(), "x");
  auto a = s.claim_generation("n1", 60'000);
  ASSERT_TRUE(a && *a);
  EXPECT_EQ((*a)->id, first->id);
  EXPECT_EQ((*a)->state, JobState::generating);
  auto b = s.claim_generation("n1", 60'000);
  ASSERT_TRUE(b && *b);
  EXPECT_EQ((*b)->id, second->id);
  auto none = s.claim_generation("n1", 60'000);
  ASSERT_TRUE(none);
  EXPECT_FALSE(*none);
  EXPECT_TRUE(s.renew_lease(first->id, "n1", 60'000));
  auto other = s.finish_generation(first->id, "n2", JobState::ready, "generated");
  ASSERT_FALSE(other);
  EXPECT_EQ(other.error().code, ErrorCode::conflict);
  auto done = s.finish_generation(first->id, "n1", JobState::ready, "generated",
                                  [](Job& j) { j.lines_total = 7; });
  ASSERT_TRUE(done) << done.error().to_string();
  EXPECT_EQ(done->lines_total, 7);
  EXPECT_FALSE(s.renew_lease(first->id, "n1", 60'000));  // finished: the lease is gone
}

// A late worker (its lease expired, the job re-claimed by another node) never overwrites.
TYPED_TEST(StoreSuite, LateWorkerNeverOverwritesAfterItsLeaseExpired) {
  auto& s = *this->store;
  auto job = s.create(sample(), "x");
  auto slow = s.claim_generation("n1", 1);
  ASSERT_TRUE(slow && *slow);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  auto requeued = s.requeue_expired_leases();
  ASSERT_TRUE(requeued);
  EXPECT_EQ(*requeued, 1);
  EXPECT_EQ(s.get(job->id)->state, JobState::queued);
  auto& other = this->peer("n2");
  auto again = other.claim_generation("n2", 60'000);
  ASSERT_TRUE(again && *again);
  EXPECT_EQ((*again)->id, job->id);
  auto late = s.finish_generation(job->id, "n1", JobState::ready, "generated",
                                  [](Job& j) { j.lines_total = 1; });
  ASSERT_FALSE(late);
  EXPECT_NE(late.error().message.find("lease lost"), std::string::npos);
  EXPECT_FALSE(s.renew_lease(job->id, "n1", 60'000));
  auto good = other.finish_generation(job->id, "n2", JobState::ready, "generated",
                                      [](Job& j) { j.lines_total = 2; });
  ASSERT_TRUE(good);
  EXPECT_EQ(s.get(job->id)->lines_total, 2);
  auto ts = s.transitions(job->id);
  ASSERT_EQ(ts.size(), 5u);  // queued, generating, queued (expired), generating, ready
  EXPECT_EQ(ts[2].reason, "lease expired: back to the queue");
}

// Workers on several nodes (threads with their own connections on PostgreSQL) claim 120 jobs:
// each is claimed exactly once.
TYPED_TEST(StoreSuite, ConcurrentClaimsTakeEachJobExactlyOnce) {
  auto& s = *this->store;
  constexpr int jobs = 120, workers = 4;
  for (int i = 0; i < jobs; ++i) ASSERT_TRUE(s.create(sample(), "x"));
  std::vector<JobStore*> stores;
  for (int w = 0; w < workers; ++w) stores.push_back(&this->peer("w" + std::to_string(w)));
  std::vector<std::vector<std::int64_t>> taken(workers);
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w)
    threads.emplace_back([&, w] {
      const std::string node = "w" + std::to_string(w);
      for (;;) {
        auto c = stores[w]->claim_generation(node, 60'000);
        if (!c || !*c) return;
        taken[w].push_back((*c)->id);
        (void)stores[w]->finish_generation((*c)->id, node, JobState::ready, "generated");
      }
    });
  for (auto& t : threads) t.join();
  std::map<std::int64_t, int> times;
  for (const auto& t : taken)
    for (auto id : t) ++times[id];
  EXPECT_EQ(times.size(), static_cast<std::size_t>(jobs));
  for (const auto& [id, n] : times) EXPECT_EQ(n, 1) << "job " << id;
  EXPECT_EQ(s.count_by_state()[JobState::ready], jobs);
}

// PostgreSQL only: the partial unique index lets one job per machine stream, whichever node
// tries (in one process the MachineRunner guarantees it for SQLite).
TEST(PostgresStore, AtMostOneActiveStreamPerMachine) {
  PostgresBackend backend;
  const std::string why = backend.setup();
  ASSERT_TRUE(why.empty()) << why;
  auto a = backend.open("n1");
  ASSERT_TRUE(a) << a.error().to_string();
  auto b = backend.open("n2");
  ASSERT_TRUE(b);
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 2; ++i) {
    auto j = (*a)->create(sample("router1"), "x");
    for (auto to : {JobState::generating, JobState::ready, JobState::waiting})
      ASSERT_TRUE((*a)->transition(j->id, to, "w"));
    ids.push_back(j->id);
  }
  ASSERT_TRUE((*a)->transition(ids[0], JobState::streaming, "start"));
  auto second = (*b)->transition(ids[1], JobState::streaming, "start");
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().code, ErrorCode::conflict);
  EXPECT_NE(second.error().message.find("router1"), std::string::npos);
  EXPECT_EQ((*b)->get(ids[1])->state, JobState::waiting);
  ASSERT_TRUE(
      (*a)->transition(ids[0], JobState::paused, "pause"));  // paused still holds the machine
  EXPECT_FALSE((*b)->transition(ids[1], JobState::streaming, "start"));
  ASSERT_TRUE((*a)->transition(ids[0], JobState::cancelled, "cancel"));
  EXPECT_TRUE((*b)->transition(ids[1], JobState::streaming, "start"));
}

TEST(PostgresStore, UnreachableServerIsAClearError) {
  auto s = open_postgres("postgresql://postgres@127.0.0.1:1/none?connect_timeout=2", "n1");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::io_error);
  EXPECT_EQ(s.error().field, "store.url");
  EXPECT_NE(s.error().message.find("cannot connect to PostgreSQL"), std::string::npos);
}

}  // namespace
}  // namespace basso::server
