#pragma once
// One machine's runner: its link, its thread, the job it streams now. It streams the oldest
// `waiting` job of its machine with start_requested (the store is the queue), translating the
// link's progress into committed checkpoints, throttled events and the paused-on-error state.
// Private to server/src; the JobManager owns one per configured machine.
//
// Locking: claim (waiting → streaming, program read, commands in place) and release (commands
// gone, final transition) happen under the manager's actions mutex, so an operator action never
// sees the job streaming without commands to reach it (job_manager.h). `mutex_` guards the
// fields marked below; lock order: actions mutex → mutex_ → JobStore's locks. The event sink,
// the metrics and the link are called without mutex_ held.

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "basso/base/clock.h"
#include "basso/server/config.h"
#include "basso/server/job_events.h"
#include "basso/server/job_store.h"
#include "basso/server/machine_link.h"
#include "basso/server/metrics.h"

namespace basso::server {

// What a runner shares with its manager.
struct RunnerContext {
  JobStore& store;
  const JobEventSink& events;
  Metrics& metrics;
  const Clock& clock;              // progress checkpoints (500 ms) and events (250 ms)
  std::mutex& actions_mutex;       // the manager's: actions, claims and releases
  std::filesystem::path jobs_dir;  // data_dir/jobs: <id>/program.nc
};

class MachineRunner {
 public:
  // `link` failed: the runner reports the link as "error" with the reason and streams nothing.
  MachineRunner(const MachineConfig& machine, Result<std::unique_ptr<MachineLink>> link,
                RunnerContext context);
  ~MachineRunner();  // stops and joins
  MachineRunner(const MachineRunner&) = delete;
  MachineRunner& operator=(const MachineRunner&) = delete;

  void start();   // the thread; it looks for work at once (jobs left waiting by a restart)
  void notify();  // a job of this machine may be ready to stream
  // Caller holds the actions mutex. No new claims; the job streaming now (if any) is committed
  // interrupted and gets feed hold + abort. Then join() waits for the thread.
  void stop_streaming();
  void join();

  // Caller holds the actions mutex: the commands of the job streamed now if that is `id`.
  std::shared_ptr<StreamCommands> commands_for(std::int64_t id) const;
  std::optional<std::int64_t> current_job() const;
  std::optional<LiveStatus> live(std::int64_t id) const;
  MachineStatus status() const;
  const MachineConfig& machine() const { return machine_; }
  const MachineLink* link() const { return link_.get(); }

 private:
  // A job this runner has claimed (committed streaming), ready to hand to its link.
  struct Claim {
    Job job;                      // as committed; resume_from_line = where the text starts
    std::string text;             // what the link streams: resume preamble + program lines
    std::int64_t preamble = 0;    // streamable preamble lines before the program's own
    std::int64_t base_acked = 0;  // streamable program lines before the resume line
    std::shared_ptr<StreamCommands> commands;
  };
  void loop();
  std::optional<Claim> claim_next();  // under the actions mutex
  void stream(const Claim& claim);
  void finish(const Job& job, const StreamOutcome& outcome);  // under the actions mutex
  void publish_machine();
  void publish(const JobEvent& event) const;

  const MachineConfig& machine_;
  std::unique_ptr<MachineLink> link_;
  std::string link_error_;  // why the link could not be created
  RunnerContext ctx_;
  std::thread thread_;

  mutable std::mutex mutex_;
  std::condition_variable wake_cv_;
  bool wake_ = true;                          // guarded by mutex_: look for work
  bool stopping_ = false;                     // guarded by mutex_
  std::shared_ptr<StreamCommands> commands_;  // guarded by mutex_: of the job streaming now
  std::optional<std::int64_t> current_;       // guarded by mutex_
  std::optional<LiveStatus> live_;            // guarded by mutex_: of current_
};

}  // namespace basso::server
