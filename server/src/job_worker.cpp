// JobManager's generation side: the worker pool.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "basso/server/job_manager.h"

namespace basso::server {

namespace {

// A write's temporaries (base/file_io.h: `name.part-<process tag>-<n>.ext`) that a kill left in the
// job's directory: the next generation writes under a new tag, so nothing would overwrite them
// (issue 18, crash loop). The job is this worker's now, so any temporary there is stale.
void remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".part-") != std::string::npos) stale.push_back(e.path());
  for (const auto& p : stale) std::filesystem::remove(p, ec);
}

}  // namespace

void JobManager::worker_loop() {
  if (store_.shared()) return claim_loop();
  for (;;) {
    std::int64_t id = 0;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [this] { return stopping_ || !generation_queue_.empty(); });
      if (stopping_) return;
      id = generation_queue_.front();
      generation_queue_.pop_front();
    }
    generate(id);
  }
}

// Several nodes (docs/scale-out.md): the queue is the store's; a worker claims the oldest queued
// job under a lease, and waits (woken by a local submit, else a short poll) only when none is.
void JobManager::claim_loop() {
  using namespace std::chrono_literals;
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
    }
    auto claimed = store_.claim_generation(config_.node_name, config_.store.lease_ms);
    // A store error is retried like an empty queue, after the wait below.
    if (const std::optional<Job> job = claimed ? std::move(*claimed) : std::nullopt) {
      CancelToken cancel;
      {
        std::lock_guard lock(mutex_);
        cancel_flags_[job->id] = cancel;
        if (stopping_) cancel.cancel();
      }
      run_generation(*job, cancel);
      continue;
    }
    std::unique_lock lock(mutex_);
    work_cv_.wait_for(lock, 50ms, [this] { return stopping_ || wakeups_ > 0; });
    if (wakeups_ > 0) --wakeups_;
  }
}

// Several nodes: heartbeat, lease renewal (a lost lease cancels the local work, e.g. after an
// operator's cancel on another node), and expired leases of dead nodes back to the queue.
void JobManager::lease_loop() {
  const auto period =
      std::chrono::milliseconds(std::max<std::int64_t>(100, config_.store.lease_ms / 3));
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    std::map<std::int64_t, CancelToken> generating = cancel_flags_;
    lock.unlock();
    (void)store_.heartbeat();
    for (auto& [id, token] : generating)
      if (auto r = store_.renew_lease(id, config_.node_name, config_.store.lease_ms);
          !r && r.error().code == ErrorCode::conflict)
        token.cancel();
    if (auto n = store_.requeue_expired_leases(); n && *n > 0) work_cv_.notify_all();
    // A node silent for dead_after_leases leases died: its streams are interrupted.
    if (auto dead =
            store_.interrupt_dead_nodes(config_.store.dead_after_leases * config_.store.lease_ms))
      for (const Job& j : *dead) publish(JobChanged{j, "interrupted: its node went silent"});
    stop_streams_ended_elsewhere();
    lock.lock();
    lease_cv_.wait_for(lock, period, [this] { return stopping_; });
  }
}

void JobManager::generate(std::int64_t id) {
  // The token is registered before the job is seen as generating, so a cancel that sees the
  // state also reaches the work.
  CancelToken cancel;
  {
    std::lock_guard lock(mutex_);
    cancel_flags_[id] = cancel;
    if (stopping_) cancel.cancel();
  }
  auto job = store_.transition_from(id, {JobState::queued}, JobState::generating,
                                    "worker picked it up", [](Job& j) {
                                      j.error.reset();
                                      j.warnings.clear();
                                      j.stage_timings.clear();
                                    });
  if (!job) {  // cancelled or deleted meanwhile
    std::lock_guard lock(mutex_);
    if (auto it = cancel_flags_.find(id); it != cancel_flags_.end() && it->second == cancel)
      cancel_flags_.erase(it);
    return;
  }
  {
    // A token cancelled while the job is (still) generating was cancelled for the job's earlier
    // queued life: cancel committed `cancelled` first, a retry queued it again and this worker
    // took it up. That cancel is done with; this generation gets a fresh token. (A cancel of this
    // generation commits `cancelled` before it cancels the token, so the state tells them apart.)
    std::lock_guard lock(mutex_);
    const auto now = store_.get(id);
    if (cancel.cancelled() && !stopping_ && now && now->state == JobState::generating) {
      cancel = CancelToken{};
      cancel_flags_[id] = cancel;
    }
  }
  run_generation(*job, cancel);
}

void JobManager::run_generation(const Job& claimed, CancelToken cancel) {
  const std::int64_t id = claimed.id;
  const std::optional<Job> job = claimed;
  const auto forget_token = [&] {
    std::lock_guard lock(mutex_);
    // A retry may already run a newer generation of this job with its own token: keep that one.
    if (auto it = cancel_flags_.find(id); it != cancel_flags_.end() && it->second == cancel)
      cancel_flags_.erase(it);
  };
  // The end of a generation: on a shared store only while this node still holds the lease.
  const auto finish = [&](JobState to, const std::string& reason,
                          const std::function<void(Job&)>& mutate = {}) {
    return store_.shared() ? store_.finish_generation(id, config_.node_name, to, reason, mutate)
                           : store_.transition(id, to, reason, mutate);
  };
  publish(JobChanged{*job, "generating"});
  const auto t0 = clock_.now();
  GenerationRequest request{*job,           data_path(job->input_file), job_dir(id),
                            config_.limits, machine(job->machine),      config_.tools_file,
                            cancel};
  Result<GenerationResult> result = fail(ErrorCode::internal, "generation did not run");
  try {
    std::error_code ec;
    std::filesystem::create_directories(request.out_dir, ec);
    remove_stale_temporaries(request.out_dir);
    result = pipeline_.generate(request);
  } catch (const std::exception& e) {  // a bug in a library: the job fails, the daemon survives
    result = fail(ErrorCode::internal, std::string("generation crashed: ") + e.what());
  }
  const double seconds = std::chrono::duration<double>(clock_.now() - t0).count();
  forget_token();
  if (cancel.cancelled()) {
    bool stopping;
    {
      std::lock_guard lock(mutex_);
      stopping = stopping_;
    }
    // Shutdown: back to queued so the next start regenerates. Cancel: already committed.
    if (stopping) (void)finish(JobState::queued, "daemon shutting down: will regenerate");
    return;
  }
  if (!result) {
    auto failed = finish(JobState::failed, "generation failed: " + result.error().message,
                         [&](Job& j) { j.error = result.error(); });
    if (failed) publish(JobChanged{*failed, "generation failed"});
    return;
  }
  metrics_.observe_generation(seconds);
  auto ready = finish(JobState::ready, "generated", [&](Job& j) {
    j.lines_total = result->lines_total;
    j.estimated_seconds = result->estimated_seconds;
    j.stage_timings = result->timings;
    j.stage_timings.push_back({"total", seconds});
    j.warnings = result->warnings;
  });
  if (!ready) return;  // cancelled while finishing (or, shared, the lease was lost)
  publish(JobChanged{*ready, "ready"});
  after_generated(*ready);
}

void JobManager::after_generated(const Job& job) {
  if (job.dry_run) return;  // a dry run stops at ready with its report
  auto waiting = store_.transition_from(job.id, {JobState::ready}, JobState::waiting,
                                        "queued on machine " + job.machine);
  if (!waiting) return;
  publish(JobChanged{*waiting, "waiting for operator"});
  notify_runner(waiting->machine);
}

}  // namespace basso::server
