// The store side of operator commands between nodes and of dead-node detection
// (docs/scale-out.md), on a real PostgreSQL (support/pg_server.h); one SQLite node has neither.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "basso/server/job_store.h"
#include "server/test_util.h"
#include "support/pg_server.h"

namespace basso::server {
namespace {

std::string fresh_database() {
  std::string error;
  auto& pg = basso::test::shared_pg_server(error);
  EXPECT_TRUE(error.empty()) << "cannot start PostgreSQL: " << error;
  return error.empty() ? pg.create_database() : "";
}

std::unique_ptr<JobStore> node(const std::string& url, const std::string& name,
                               const std::vector<std::string>& machines) {
  auto s = open_postgres(url, name);
  EXPECT_TRUE(s) << s.error().to_string();
  if (!s) return nullptr;
  EXPECT_TRUE((*s)->join(machines));
  return std::move(*s);
}

// A job of `machine` moved along to `state` (waiting or streaming).
std::int64_t job_in(JobStore& s, const std::string& machine, JobState state) {
  Job j;
  j.name = "j";
  j.machine = machine;
  j.spec_json = "{}";
  auto c = s.create(j, "x");
  EXPECT_TRUE(c);
  for (auto to : {JobState::generating, JobState::ready, JobState::waiting, JobState::streaming}) {
    EXPECT_TRUE(s.transition(c->id, to, "w"));
    if (to == state) break;
  }
  return c->id;
}

TEST(PostgresStore, CommandsReachTheirNodeOnceInOrderAndExpireUntaken) {
  const auto url = fresh_database();
  ASSERT_FALSE(url.empty());
  auto a = node(url, "a", {"router-a"});
  auto b = node(url, "b", {"router-b"});
  ASSERT_TRUE(a && b);
  const auto owners = b->machine_owners();
  ASSERT_EQ(owners.size(), 2u);
  EXPECT_EQ(owners[0].machine, "router-a");
  EXPECT_EQ(owners[0].node, "a");
  EXPECT_GT(owners[0].heartbeat_ms, 0);
  EXPECT_EQ(owners[1].node, "b");

  const auto job = job_in(*a, "router-a", JobState::streaming);
  auto pause = b->send_command({0, "a", job, "pause", "b", "", std::nullopt});
  auto cancel = b->send_command({0, "a", job, "cancel", "b", "", std::nullopt});
  ASSERT_TRUE(pause && cancel);
  EXPECT_TRUE(b->take_commands().empty()) << "b's commands are not a's";
  const auto taken = a->take_commands();
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0].id, *pause);
  EXPECT_EQ(taken[0].action, "pause");
  EXPECT_EQ(taken[0].from_node, "b");
  EXPECT_EQ(taken[1].action, "cancel");
  EXPECT_TRUE(a->take_commands().empty()) << "a command is taken once";
  EXPECT_FALSE(*b->expire_command(*pause)) << "taken up: too late to expire";
  ASSERT_TRUE(a->finish_command(*pause, std::nullopt));
  ASSERT_TRUE(a->finish_command(*cancel, Error{ErrorCode::conflict, "no"}));
  EXPECT_EQ(b->command(*pause)->state, "done");
  EXPECT_FALSE(b->command(*pause)->error);
  EXPECT_EQ(b->command(*cancel)->state, "failed");
  EXPECT_EQ(b->command(*cancel)->error->code, ErrorCode::conflict);
  EXPECT_EQ(b->command(*cancel)->error->message, "no");

  auto late = b->send_command({0, "a", job, "resume", "b", "", std::nullopt});
  ASSERT_TRUE(late);
  EXPECT_TRUE(*b->expire_command(*late));
  EXPECT_TRUE(a->take_commands().empty()) << "an expired command is never carried out";
  EXPECT_EQ(b->command(*late)->state, "expired");
  EXPECT_FALSE(b->command(999999));
}

TEST(PostgresStore, ASilentNodesStreamsBecomeInterruptedOthersStay) {
  const auto url = fresh_database();
  ASSERT_FALSE(url.empty());
  auto a = node(url, "a", {"router-a"});
  auto b = node(url, "b", {"router-b"});
  ASSERT_TRUE(a && b);
  const auto streams_a = job_in(*a, "router-a", JobState::streaming);
  const auto paused_a = job_in(*a, "router-a", JobState::waiting);  // waiting: not a stream
  const auto streams_b = job_in(*b, "router-b", JobState::streaming);
  auto none = b->interrupt_dead_nodes(60'000);  // a beat just now
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(b->heartbeat());
  auto dead = b->interrupt_dead_nodes(10);  // a silent for 10 ms; b beat just now
  ASSERT_TRUE(dead);
  ASSERT_EQ(dead->size(), 1u);
  EXPECT_EQ((*dead)[0].id, streams_a);
  EXPECT_EQ(b->get(streams_a)->state, JobState::interrupted);
  EXPECT_EQ(b->get(streams_a)->error->code, ErrorCode::connection_lost);
  EXPECT_NE(b->transitions(streams_a).back().reason.find("node a went silent"), std::string::npos);
  EXPECT_EQ(b->get(paused_a)->state, JobState::waiting);
  EXPECT_EQ(b->get(streams_b)->state, JobState::streaming) << "a node never interrupts itself";
  auto again = b->interrupt_dead_nodes(10);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->empty()) << "interrupted once";
}

TEST(SqliteStore, OneNodeHasNoRegistryNoCommandsAndNoDeadNodes) {
  test::TempDir dir;
  auto s = JobStore::open(dir.path() / "jobs.db");
  ASSERT_TRUE(s);
  EXPECT_TRUE((*s)->machine_owners().empty());
  EXPECT_TRUE((*s)->take_commands().empty());
  auto sent = (*s)->send_command({0, "x", 1, "pause", "local", "", std::nullopt});
  ASSERT_FALSE(sent);
  EXPECT_EQ(sent.error().code, ErrorCode::unsupported);
  auto dead = (*s)->interrupt_dead_nodes(1);
  ASSERT_TRUE(dead);
  EXPECT_TRUE(dead->empty());
}

}  // namespace
}  // namespace basso::server
