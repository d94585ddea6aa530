// JobManager's generation side: the worker pool.
#include <chrono>

#include "basso/server/job_manager.h"

namespace basso::server {

void JobManager::worker_loop() {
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

void JobManager::generate(std::int64_t id) {
  // The token is registered before the job is seen as generating, so a cancel that sees the
  // state also reaches the work.
  CancelToken cancel;
  const auto forget_token = [&] {
    std::lock_guard lock(mutex_);
    // A retry may already run a newer generation of this job with its own token: keep that one.
    if (auto it = cancel_flags_.find(id); it != cancel_flags_.end() && it->second == cancel)
      cancel_flags_.erase(it);
  };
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
    forget_token();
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
  publish(JobChanged{*job, "generating"});
  const auto t0 = clock_.now();
  GenerationRequest request{*job,           data_path(job->input_file), job_dir(id),
                            config_.limits, machine(job->machine),      config_.tools_file,
                            cancel};
  Result<GenerationResult> result = fail(ErrorCode::internal, "generation did not run");
  try {
    std::error_code ec;
    std::filesystem::create_directories(request.out_dir, ec);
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
    if (stopping)
      (void)store_.transition(id, JobState::queued, "daemon shutting down: will regenerate");
    return;
  }
  if (!result) {
    auto failed =
        store_.transition(id, JobState::failed, "generation failed: " + result.error().message,
                          [&](Job& j) { j.error = result.error(); });
    if (failed) publish(JobChanged{*failed, "generation failed"});
    return;
  }
  metrics_.observe_generation(seconds);
  auto ready = store_.transition(id, JobState::ready, "generated", [&](Job& j) {
    j.lines_total = result->lines_total;
    j.estimated_seconds = result->estimated_seconds;
    j.stage_timings = result->timings;
    j.stage_timings.push_back({"total", seconds});
    j.warnings = result->warnings;
  });
  if (!ready) return;  // cancelled while finishing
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
