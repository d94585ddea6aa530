#include "basso/server/job_manager.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include "api_json.h"
#include "basso/server/resume.h"

namespace basso::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

JobManager::JobManager(const DaemonConfig& config, JobStore& store, Pipeline& pipeline,
                       LinkFactory links, EventBus& events, Metrics& metrics)
    : config_(config), store_(store), pipeline_(pipeline), link_factory_(std::move(links)),
      events_(events), metrics_(metrics) {}

JobManager::~JobManager() { shutdown(); }

Result<void> JobManager::start() {
  auto rec = store_.recover();
  if (!rec) return std::unexpected(rec.error());
  recovered_ = *rec;
  for (const auto& m : config_.machines) {
    auto runner = std::make_unique<Runner>();
    runner->config = &m;
    auto link = link_factory_(m);
    if (link) runner->link = std::move(*link);
    else runner->link_error = link.error().to_string();
    runners_[m.name] = std::move(runner);
  }
  std::lock_guard lock(mutex_);
  started_ = true;
  for (const Job& j : store_.list({.state = JobState::queued, .limit = 1 << 30}))
    generation_queue_.push_front(j.id);  // list is newest first: push_front keeps oldest first
  for (int i = 0; i < config_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
  for (auto& [name, r] : runners_) r->thread = std::thread([this, rp = r.get()] { runner_loop(*rp); });
  return {};
}

void JobManager::shutdown() {
  std::vector<std::shared_ptr<StreamCommands>> streams;
  {
    std::lock_guard act_lock(actions_mutex_);  // no claim or action between here and the holds
    std::lock_guard lock(mutex_);
    if (!started_ || stopping_) return;
    stopping_ = true;
    for (auto& [id, token] : cancel_flags_) token.cancel();
    for (auto& [name, r] : runners_)
      if (r->commands && r->current_job) {
        // Commit first, then act: the job is interrupted where it stands; the machine holds.
        auto job = store_.get(*r->current_job);
        if (job && (job->state == JobState::streaming || job->state == JobState::paused)) {
          auto t = store_.transition(job->id, JobState::interrupted,
                                     "daemon shutting down: feed hold at acknowledged line " +
                                         std::to_string(job->last_acked_line),
                                     [](Job& j) { j.error = Error{ErrorCode::cancelled, "daemon shut down"}; });
          if (t) publish_job(*t, "shutdown");
        }
        streams.push_back(r->commands);
      }
  }
  for (auto& c : streams) {
    c->post(StreamCommands::Kind::hold);
    c->post(StreamCommands::Kind::abort);
  }
  work_cv_.notify_all();
  runner_cv_.notify_all();
  for (auto& w : workers_) w.join();
  for (auto& [name, r] : runners_)
    if (r->thread.joinable()) r->thread.join();
}

fs::path JobManager::job_dir(std::int64_t id) const { return config_.data_dir / "jobs" / std::to_string(id); }

const MachineConfig* JobManager::machine(const std::string& name) const {
  for (const auto& m : config_.machines)
    if (m.name == name) return &m;
  return nullptr;
}

std::optional<LiveStatus> JobManager::live(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  auto it = live_.find(id);
  if (it == live_.end()) return std::nullopt;
  return it->second;
}

std::optional<MachineStatus> JobManager::machine_status(const std::string& name) const {
  auto it = runners_.find(name);
  if (it == runners_.end()) return std::nullopt;
  if (!it->second->link) return MachineStatus{.link = "error", .last_error = it->second->link_error};
  return it->second->link->status();
}

std::optional<std::int64_t> JobManager::machine_current_job(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = runners_.find(name);
  if (it == runners_.end()) return std::nullopt;
  return it->second->current_job;
}

const MachineLink* JobManager::link(const std::string& name) const {
  auto it = runners_.find(name);
  return it == runners_.end() ? nullptr : it->second->link.get();
}

void JobManager::publish_job(const Job& job, const std::string& reason) {
  events_.publish("job", job_event_json(job, reason));
}

void JobManager::enqueue_generation(std::int64_t id) {
  {
    std::lock_guard lock(mutex_);
    generation_queue_.push_back(id);
  }
  work_cv_.notify_one();
}

void JobManager::notify_runners() { runner_cv_.notify_all(); }

Result<Job> JobManager::submit(const SubmitRequest& req) {
  if (!req.machine.empty() && !machine(req.machine)) {
    Error e{ErrorCode::invalid_spec, "no machine named '" + req.machine + "' (see GET /api/machines)"};
    e.field = "machine";
    return std::unexpected(e);
  }
  if (req.machine.empty() && !req.dry_run) {
    Error e{ErrorCode::invalid_spec, "a job needs a machine unless it is a dry run"};
    e.field = "machine";
    return std::unexpected(e);
  }
  if (store_.count_live() >= config_.limits.max_queued_jobs)
    return fail(ErrorCode::too_large, "the queue is full (" + std::to_string(config_.limits.max_queued_jobs) +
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
  publish_job(*created, "submitted");
  enqueue_generation(created->id);
  return created;
}

}  // namespace basso::server
