#pragma once
// The job manager: turns submissions and operator actions into committed transitions and then
// acts on them. Generation runs on a worker pool (config.workers threads, separate from the HTTP
// I/O threads); each machine has one runner thread and its own queue (waiting jobs for that
// machine, oldest first, streamed only after start_requested — the operator's start or the
// machine's auto_start).
//
// Ordering contract: every state change is committed to the JobStore before it is acted on (a
// cancel is stored as `cancelled`, then the worker's cancel flag is set or feed hold + soft reset
// is sent). A crash between the two leaves a state recovery understands.
//
// Atomicity contract (issue #10): an operator action's check and its effect are one step against
// the runners. act() holds actions_mutex_ from reading the state to acting on it, and a runner
// holds it while it claims a job (waiting → streaming, program read, stream commands in place)
// and while it releases one (commands gone, final transition). So an action never sees a job
// streaming without the runner's commands to reach it, and a deleted job is never claimed.
// The generation workers do not take it: their moves are check-and-set transitions in the store,
// and the store re-checks each action's refusal under its own write lock.
//
// Lock order: actions_mutex_ → mutex_ → JobStore's locks; EventBus and link locks are leaves
// (never held while calling back into the manager).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "basso/server/config.h"
#include "basso/server/event_bus.h"
#include "basso/server/job_store.h"
#include "basso/server/machine_link.h"
#include "basso/server/metrics.h"
#include "basso/server/pipeline.h"

namespace basso::server {

struct SubmitRequest {
  InputKind kind = InputKind::image;
  std::string input_file;  // relative to the data dir (uploads/<random>.<ext>)
  std::string spec_json;   // job spec without the daemon's keys
  std::string name;
  std::string machine;     // must name a configured machine unless dry_run
  bool dry_run = false;
};

// Live, not persisted: what the streamer last said.
struct LiveStatus {
  std::optional<double> remaining_seconds;
  std::string machine_state;
};

class JobManager {
 public:
  JobManager(const DaemonConfig& config, JobStore& store, Pipeline& pipeline, LinkFactory links,
             EventBus& events, Metrics& metrics);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Recovers interrupted work (see JobStore::recover), creates the machine links and starts the
  // worker and runner threads. Re-queues jobs left queued.
  Result<void> start();
  // Graceful stop: no new work; streaming machines get a feed hold and their jobs become
  // interrupted (committed); generation is cancelled back to queued; threads joined. Idempotent.
  void shutdown();

  // Creates the job (queued, or waiting for a G-code input that needs no generation) after
  // checking the machine and the queue limit.
  Result<Job> submit(const SubmitRequest& request);
  // start, pause, resume, cancel, retry, remove. `from_line` only for retry (1-based program.nc
  // line; nullopt = from the start). conflict with the reason when the state does not allow it.
  Result<Job> act(std::int64_t id, JobAction action, std::optional<std::int64_t> from_line = {});

  std::filesystem::path job_dir(std::int64_t id) const;
  std::filesystem::path data_path(const std::string& relative) const { return config_.data_dir / relative; }
  const DaemonConfig& config() const { return config_; }
  JobStore& store() { return store_; }
  std::optional<LiveStatus> live(std::int64_t id) const;
  // nullptr for an unknown machine.
  const MachineConfig* machine(const std::string& name) const;
  std::optional<MachineStatus> machine_status(const std::string& name) const;
  std::optional<std::int64_t> machine_current_job(const std::string& name) const;
  const std::vector<Recovered>& recovered() const { return recovered_; }
  // Test access to a machine's link (simulated controllers record executed lines).
  const MachineLink* link(const std::string& name) const;

 private:
  // A job a runner has claimed (committed streaming), ready to hand to its link.
  struct Claim {
    Job job;
    std::string text;             // what the link streams: resume preamble + program lines
    std::int64_t preamble = 0;    // streamable preamble lines before the program's own
    std::int64_t base_acked = 0;  // streamable program lines before the resume line
    std::shared_ptr<StreamCommands> commands;
  };
  struct Runner {
    const MachineConfig* config = nullptr;
    std::unique_ptr<MachineLink> link;
    std::string link_error;           // why the link could not be created
    std::thread thread;
    std::shared_ptr<StreamCommands> commands;  // of the job streaming now
    std::optional<std::int64_t> current_job;
  };

  void worker_loop();
  void generate(std::int64_t id);
  void runner_loop(Runner& runner);
  std::optional<std::int64_t> next_for(const std::string& machine) const;
  // Under actions_mutex_: the oldest started waiting job → streaming, prepared; nullopt if none.
  std::optional<Claim> claim_next(Runner& runner);
  void stream_job(Runner& runner, const Claim& claim);
  void finish_stream(const Job& job, const StreamOutcome& outcome);
  void after_generated(const Job& job);
  void enqueue_generation(std::int64_t id);
  void notify_runners();
  void publish_job(const Job& job, const std::string& reason);
  void publish_machine(const Runner& runner);
  Result<Job> do_act(const Job& job, JobAction action, std::optional<std::int64_t> from_line);
  Result<Job> retry(const Job& job, std::optional<std::int64_t> from_line);

  DaemonConfig config_;
  JobStore& store_;
  Pipeline& pipeline_;
  LinkFactory link_factory_;
  EventBus& events_;
  Metrics& metrics_;
  std::vector<Recovered> recovered_;

  std::mutex actions_mutex_;  // an action's check-and-act; a runner's claim and release

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable work_cv_, runner_cv_;
  std::deque<std::int64_t> generation_queue_;
  std::map<std::int64_t, CancelToken> cancel_flags_;  // jobs generating now
  std::map<std::int64_t, LiveStatus> live_;
  std::map<std::string, std::unique_ptr<Runner>> runners_;
  std::vector<std::thread> workers_;
  bool stopping_ = false;
  bool started_ = false;
};

}  // namespace basso::server
