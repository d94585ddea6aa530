#pragma once
// The job manager: turns submissions and operator actions into committed transitions and then
// acts on them. Generation runs on a worker pool (config.workers threads, separate from the HTTP
// I/O threads); each machine has a MachineRunner (machine_runner.h: one thread, its link, its
// queue — waiting jobs for that machine, oldest first, streamed only after start_requested: the
// operator's start or the machine's auto_start).
//
// Seams: the pipeline (generation), the link factory (machines), the clock (progress throttling
// and timings) and the event sink (typed events, job_events.h) are injected, so the manager runs
// in tests without a socket and without waiting on wall-clock time.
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
// Lock order: actions_mutex_ → mutex_ or a runner's mutex → JobStore's locks. The event sink and
// the links' own locks are leaves: nothing calls back into the manager while holding them.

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

#include "basso/base/cancel.h"
#include "basso/base/clock.h"
#include "basso/server/config.h"
#include "basso/server/job_events.h"
#include "basso/server/job_store.h"
#include "basso/server/machine_link.h"
#include "basso/server/metrics.h"
#include "basso/server/pipeline.h"

namespace basso::server {

class MachineRunner;

struct SubmitRequest {
  InputKind kind = InputKind::image;
  std::string input_file;  // relative to the data dir (uploads/<random>.<ext>)
  std::string spec_json;   // job spec without the daemon's keys
  std::string name;
  std::string machine;  // must name a configured machine unless dry_run
  bool dry_run = false;
};

// What an operator action came to (JobManager::request).
struct ActOutcome {
  Job job;                      // as committed; when pending, as it is now
  std::int64_t command_id = 0;  // > 0: carried out by the node owning the machine (a command)
  std::string node;             // the node that carried it out (or is to)
  bool pending = false;         // the owner took the command but had not answered in time
};

class JobManager {
 public:
  // `clock` must outlive the manager (default: the steady clock).
  JobManager(const DaemonConfig& config, JobStore& store, Pipeline& pipeline, LinkFactory links,
             JobEventSink events, Metrics& metrics, const Clock& clock = steady_clock());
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
  // act(), from any node (job_commands.cpp): on a shared store, start/pause/resume/cancel of a
  // job whose machine another node owns is stored as a command for that node, which carries it
  // out; the answer is the owner's (waiting up to store.command_wait_ms), pending when it took
  // the command but has not answered yet, or unavailable when it never took it (then the
  // command is expired, never carried out later). Every other action is act().
  Result<ActOutcome> request(std::int64_t id, JobAction action,
                             std::optional<std::int64_t> from_line = {});
  // A command for this node was stored: the command loop looks now (else within 500 ms).
  void wake_commands();

  std::filesystem::path job_dir(std::int64_t id) const;
  std::filesystem::path data_path(const std::string& relative) const {
    return config_.data_dir / relative;
  }
  const DaemonConfig& config() const { return config_; }
  JobStore& store() { return store_; }
  std::optional<LiveStatus> live(std::int64_t id) const;
  // nullptr for an unknown machine.
  const MachineConfig* machine(const std::string& name) const;
  std::optional<MachineStatus> machine_status(const std::string& name) const;
  std::optional<std::int64_t> machine_current_job(const std::string& name) const;
  const std::vector<Recovered>& recovered() const { return recovered_; }
  // Posts a real-time override (feed / rapid) to the job streaming on `machine`
  // (job_overrides.cpp): not_found, unsupported (Modbus machines), conflict (nothing streams).
  Result<void> post_override(const std::string& machine, StreamCommands::Kind kind);
  // Test access to a machine's link (simulated controllers record executed lines).
  const MachineLink* link(const std::string& name) const;

  static const Clock& steady_clock();

 private:
  void worker_loop();
  void claim_loop();    // shared store: claim from it under a lease
  void lease_loop();    // shared store: heartbeat, renewals, expired leases, dead nodes
  void command_loop();  // shared store: this node's commands; runners look for started jobs
  void run_commands();
  void stop_streams_ended_elsewhere();  // shared store: a stream another node interrupted
  void generate(std::int64_t id);
  void run_generation(const Job& claimed, CancelToken cancel);
  void after_generated(const Job& job);
  void queue_stranded_ready_jobs();  // recovery: ready machine jobs a crash left → waiting
  void enqueue_generation(std::int64_t id);
  void notify_runner(const std::string& machine);
  void publish(const JobEvent& event) const;
  Result<Job> do_act(const Job& job, JobAction action, std::optional<std::int64_t> from_line);
  Result<Job> retry(const Job& job, std::optional<std::int64_t> from_line);
  std::shared_ptr<StreamCommands> commands_for(std::int64_t id) const;  // under actions_mutex_

  DaemonConfig config_;
  JobStore& store_;
  Pipeline& pipeline_;
  LinkFactory link_factory_;
  JobEventSink events_;
  Metrics& metrics_;
  const Clock& clock_;
  std::vector<Recovered> recovered_;
  // One per configured machine, made in start() and never changed after (read without a lock).
  std::map<std::string, std::unique_ptr<MachineRunner>> runners_;

  std::mutex actions_mutex_;  // an action's check-and-act; a runner's claim and release

  mutable std::mutex mutex_;  // guards the generation side below
  std::condition_variable work_cv_;
  std::deque<std::int64_t> generation_queue_;
  std::map<std::int64_t, CancelToken> cancel_flags_;  // jobs generating now
  std::vector<std::thread> workers_;
  int wakeups_ = 0;  // shared store: local submits not yet seen by a claim loop
  std::condition_variable lease_cv_;
  std::thread lease_thread_;  // shared store only
  std::condition_variable command_cv_;
  bool command_wake_ = false;   // guarded by mutex_
  std::thread command_thread_;  // shared store only
  bool stopping_ = false;
  bool started_ = false;
};

}  // namespace basso::server
