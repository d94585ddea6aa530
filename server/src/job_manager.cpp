#include "basso/server/job_manager.h"

#include "machine_runner.h"

namespace basso::server {

namespace fs = std::filesystem;

const Clock& JobManager::steady_clock() {
  static const SteadyClock clock;
  return clock;
}

JobManager::JobManager(const DaemonConfig& config, JobStore& store, Pipeline& pipeline,
                       LinkFactory links, JobEventSink events, Metrics& metrics, const Clock& clock)
    : config_(config),
      store_(store),
      pipeline_(pipeline),
      link_factory_(std::move(links)),
      events_(std::move(events)),
      metrics_(metrics),
      clock_(clock) {}

JobManager::~JobManager() { shutdown(); }

Result<void> JobManager::start() {
  std::vector<std::string> names;
  names.reserve(config_.machines.size());
  for (const auto& m : config_.machines) names.push_back(m.name);
  if (auto joined = store_.join(names); !joined) return joined;
  auto rec = store_.recover();
  if (!rec) return std::unexpected(rec.error());
  recovered_ = *rec;
  const RunnerContext context{store_, events_,        metrics_,
                              clock_, actions_mutex_, config_.data_dir / "jobs"};
  for (const auto& m : config_.machines)
    runners_[m.name] = std::make_unique<MachineRunner>(m, link_factory_(m), context);
  if (!store_.shared()) queue_stranded_ready_jobs();  // before any worker makes new ready jobs
  {
    std::lock_guard lock(mutex_);
    started_ = true;
    if (!store_.shared())  // a shared store is its own queue (claim_loop)
      for (const Job& j : store_.list({.state = JobState::queued, .limit = 1 << 30}))
        generation_queue_.push_front(j.id);  // list is newest first: push_front keeps oldest first
    if (store_.shared()) {
      lease_thread_ = std::thread([this] { lease_loop(); });
      command_thread_ = std::thread([this] { command_loop(); });
    }
    for (int i = 0; i < config_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
    for (auto& [name, r] : runners_) r->start();
  }
  return {};
}

// A generation ends with two commits, `ready` then `waiting` (after_generated); a crash between
// them (issue 18, crash loop) left a machine job at ready, where nothing moves it on and `start`
// refuses it. Recovery finishes the step. (On a shared store a ready job may be another node's
// to move on, so only the single-node store does this.)
void JobManager::queue_stranded_ready_jobs() {
  for (const Job& j : store_.list({.state = JobState::ready, .limit = 1 << 30})) {
    if (j.dry_run) continue;  // a dry run stops at ready
    after_generated(j);
    if (auto now = store_.get(j.id); now && now->state == JobState::waiting)
      recovered_.push_back(Recovered{j.id, JobState::ready, JobState::waiting});
  }
}

void JobManager::shutdown() {
  {
    std::lock_guard act_lock(actions_mutex_);  // no claim or action between here and the holds
    {
      std::lock_guard lock(mutex_);
      if (!started_ || stopping_) return;
      stopping_ = true;
      for (auto& [id, token] : cancel_flags_) token.cancel();
    }
    for (auto& [name, r] : runners_) r->stop_streaming();
  }
  work_cv_.notify_all();
  lease_cv_.notify_all();
  command_cv_.notify_all();
  for (auto& w : workers_) w.join();
  if (lease_thread_.joinable()) lease_thread_.join();
  if (command_thread_.joinable()) command_thread_.join();
  for (auto& [name, r] : runners_) r->join();
}

fs::path JobManager::job_dir(std::int64_t id) const {
  return config_.data_dir / "jobs" / std::to_string(id);
}

const MachineConfig* JobManager::machine(const std::string& name) const {
  for (const auto& m : config_.machines)
    if (m.name == name) return &m;
  return nullptr;
}

std::optional<LiveStatus> JobManager::live(std::int64_t id) const {
  for (const auto& [name, r] : runners_)
    if (auto l = r->live(id)) return l;
  return std::nullopt;
}

std::optional<MachineStatus> JobManager::machine_status(const std::string& name) const {
  auto it = runners_.find(name);
  if (it == runners_.end()) return std::nullopt;
  return it->second->status();
}

std::optional<std::int64_t> JobManager::machine_current_job(const std::string& name) const {
  auto it = runners_.find(name);
  if (it == runners_.end()) return std::nullopt;
  return it->second->current_job();
}

const MachineLink* JobManager::link(const std::string& name) const {
  auto it = runners_.find(name);
  return it == runners_.end() ? nullptr : it->second->link();
}

std::shared_ptr<StreamCommands> JobManager::commands_for(std::int64_t id) const {
  for (const auto& [name, r] : runners_)
    if (auto c = r->commands_for(id)) return c;
  return nullptr;
}

void JobManager::publish(const JobEvent& event) const {
  if (events_) events_(event);
}

void JobManager::enqueue_generation(std::int64_t id) {
  {
    std::lock_guard lock(mutex_);
    if (store_.shared())
      ++wakeups_;  // the job is in the shared queue already
    else
      generation_queue_.push_back(id);
  }
  work_cv_.notify_one();
}

void JobManager::notify_runner(const std::string& machine) {
  if (auto it = runners_.find(machine); it != runners_.end()) it->second->notify();
}

Result<Job> JobManager::submit(const SubmitRequest& req) {
  if (!req.machine.empty() && !machine(req.machine)) {
    Error e{ErrorCode::invalid_spec,
            "no machine named '" + req.machine + "' (see GET /api/machines)"};
    e.field = "machine";
    return std::unexpected(e);
  }
  if (req.machine.empty() && !req.dry_run) {
    Error e{ErrorCode::invalid_spec, "a job needs a machine unless it is a dry run"};
    e.field = "machine";
    return std::unexpected(e);
  }
  if (store_.count_live() >= config_.limits.max_queued_jobs)
    return fail(ErrorCode::too_large, "the queue is full (" +
                                          std::to_string(config_.limits.max_queued_jobs) +
                                          " live jobs, limits.max_queued_jobs)");
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return fail(ErrorCode::conflict, "the daemon is shutting down");
  }
  Job job;
  job.name = req.name;
  job.machine = req.machine;
  job.input_kind = req.kind;
  job.input_file = req.input_file;
  job.spec_json = req.spec_json;
  job.dry_run = req.dry_run;
  const MachineConfig* m = machine(req.machine);
  job.start_requested = m && m->auto_start;
  auto created = store_.create(job, "submitted");
  if (!created) return created;
  std::error_code ec;
  fs::create_directories(job_dir(created->id), ec);
  publish(JobChanged{*created, "submitted"});
  enqueue_generation(created->id);
  return created;
}

}  // namespace basso::server
