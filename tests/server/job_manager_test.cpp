// JobManager without a socket and without sleeps: a real store (SQLite in a temp dir), the real
// pipeline and the real simulated machine, with the injected seams — a ManualClock that never
// moves unless told and a recording event sink the test waits on (condition variable). The
// manager's events are values (job_events.h), not JSON.
#include <sqlite3.h>

#include <barrier>
#include <thread>

#include "server/manager_fixture.h"

namespace basso::server {
namespace {

using test::JobManagerTest;

TEST_F(JobManagerTest, AJobGoesThroughEveryStateAsTypedEvents) {
  const auto id = submit_program(test::square_program(1));
  ASSERT_TRUE(log.wait_state(id, JobState::waiting));
  EXPECT_FALSE(jobs->machine_current_job("router1")) << "waits for the operator's start";
  ASSERT_TRUE(jobs->act(id, JobAction::start));
  const auto done = log.wait_state(id, JobState::done);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state, JobState::done);
  EXPECT_EQ(done->lines_acked, done->lines_total);
  using S = JobState;
  EXPECT_EQ(log.states_of(id), (std::vector<S>{S::queued, S::generating, S::ready, S::waiting,
                                               S::streaming, S::done}));
  EXPECT_FALSE(log.all<MachineChanged>().empty());
  EXPECT_EQ(log.all<MachineChanged>().back().machine->name, "router1");
}

TEST_F(JobManagerTest, TheInjectedClockThrottlesProgress) {
  // The ManualClock never moves: the first progress report is published (the throttle starts
  // "a second ago"), every later one is held back — however long the stream takes in real time.
  const auto id = submit_program(test::square_program(6));
  ASSERT_TRUE(log.wait_state(id, JobState::waiting));
  ASSERT_TRUE(jobs->act(id, JobAction::start));
  ASSERT_EQ(log.wait_state(id, JobState::done)->state, JobState::done);
  EXPECT_EQ(log.all<JobProgress>().size(), 1u);
  EXPECT_EQ(store->get(id)->lines_acked, store->get(id)->lines_total)
      << "the final counters are committed";
}

TEST_F(JobManagerTest, ActionsRefusedByStateNameTheState) {
  const auto id = submit_program(test::square_program(1), /*dry_run=*/true);
  ASSERT_EQ(log.wait_state(id, JobState::ready)->state, JobState::ready);
  auto pause = jobs->act(id, JobAction::pause);
  ASSERT_FALSE(pause);
  EXPECT_EQ(pause.error().code, ErrorCode::conflict);
  EXPECT_NE(pause.error().message.find("ready"), std::string::npos);
  EXPECT_EQ(jobs->act(id, JobAction::start).error().code, ErrorCode::conflict);  // dry run
  EXPECT_EQ(jobs->act(999, JobAction::cancel).error().code, ErrorCode::not_found);
  ASSERT_TRUE(jobs->act(id, JobAction::remove));
  EXPECT_FALSE(store->get(id));
  EXPECT_EQ(log.all<JobDeleted>().size(), 1u);
}

// Issue #10 at the manager: start and delete from two threads at once, many times. Whatever
// order they take, the machine never streams a job the store no longer has.
TEST_F(JobManagerTest, ConcurrentStartAndDeleteNeverStreamADeletedJob) {
  std::vector<std::int64_t> deleted;
  for (int round = 0; round < 25; ++round) {
    const auto id = submit_program("G21 G90\nG0 X" + std::to_string(round + 1) + ".25 Y0\nG0 Z5\n");
    ASSERT_TRUE(log.wait_state(id, JobState::waiting));
    std::barrier both(2);
    Result<Job> started = fail(ErrorCode::internal, "not run");
    std::thread starter([&] {
      both.arrive_and_wait();
      started = jobs->act(id, JobAction::start);
    });
    both.arrive_and_wait();
    auto removed = jobs->act(id, JobAction::remove);
    starter.join();
    if (auto current = jobs->machine_current_job("router1")) {
      EXPECT_TRUE(store->get(*current))
          << "streaming job " << *current << " that the store no longer has";
    }
    if (removed) {
      // Deleted while still waiting: it must never stream. (When the start won and the short
      // program ran to the end before the delete came, the delete removed a finished job.)
      if (removed->state == JobState::waiting) deleted.push_back(round + 1);
      EXPECT_TRUE(removed->state == JobState::waiting || removed->state == JobState::done)
          << to_string(removed->state);
      EXPECT_FALSE(store->get(id));
    } else {
      EXPECT_EQ(removed.error().code, ErrorCode::conflict) << removed.error().message;
      EXPECT_EQ(log.wait_state(id, JobState::done)->state, JobState::done);
    }
  }
  // A last job, started after all of them: once it is done the runner has passed every deleted one.
  const auto last = submit_program("G21 G90\nG0 X99.25 Y0\n");
  ASSERT_TRUE(log.wait_state(last, JobState::waiting));
  ASSERT_TRUE(jobs->act(last, JobAction::start));
  ASSERT_EQ(log.wait_state(last, JobState::done)->state, JobState::done);
  const auto lines = executed();
  for (int marker : deleted) {
    EXPECT_EQ(std::count(lines.begin(), lines.end(), "G0X" + std::to_string(marker) + ".25Y0"), 0)
        << "deleted job " << marker << " was streamed";
  }
  EXPECT_EQ(std::count(lines.begin(), lines.end(), "G0X99.25Y0"), 1);
}

// Found while writing the crash loop (tests/e2e/daemon_crash_loop_test.cpp): a kill between a
// generation's `ready` and `waiting` commits left the machine job at ready for good.
TEST_F(JobManagerTest, RegressionCrashBetweenReadyAndWaitingIsQueuedOnRestart) {
  const auto id = submit_program("G0 X1\n");
  const auto dry = submit_program("G0 X2\n", true);
  ASSERT_TRUE(log.wait_state(id, JobState::waiting));
  ASSERT_TRUE(log.wait_state(dry, JobState::ready));
  jobs->shutdown();
  jobs.reset();
  store.reset();
  {  // What the crash left: the job's last commit was `ready` (no action leads back there).
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((config.data_dir / "basso.db").c_str(), &db), SQLITE_OK);
    const std::string sql = "UPDATE jobs SET state = 'ready' WHERE id = " + std::to_string(id);
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  auto reopened = JobStore::open(config.data_dir / "basso.db");
  ASSERT_TRUE(reopened);
  store = std::move(*reopened);
  ASSERT_EQ(store->get(id)->state, JobState::ready);
  jobs = std::make_unique<JobManager>(config, *store, pipeline, make_machine_link, log.sink(),
                                      metrics, clock);
  ASSERT_TRUE(jobs->start());
  EXPECT_EQ(store->get(id)->state, JobState::waiting);
  EXPECT_EQ(store->get(dry)->state, JobState::ready) << "a dry run stops at ready";
  ASSERT_EQ(jobs->recovered().size(), 1u);
  EXPECT_EQ(jobs->recovered()[0].job_id, id);
  EXPECT_EQ(jobs->recovered()[0].from, JobState::ready);
  EXPECT_EQ(jobs->recovered()[0].to, JobState::waiting);
}

}  // namespace
}  // namespace basso::server
