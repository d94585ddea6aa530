// JobManager's operator actions: start, pause, resume, cancel, retry, delete.
#include <filesystem>
#include <fstream>

#include "basso/server/job_manager.h"
#include "basso/server/resume.h"

namespace basso::server {

Result<Job> JobManager::act(std::int64_t id, JobAction action,
                            std::optional<std::int64_t> from_line) {
  // The whole check-and-act against the runners' claims and releases (see job_manager.h).
  std::lock_guard act_lock(actions_mutex_);
  auto job = store_.get(id);
  if (!job) return fail(ErrorCode::not_found, "no job " + std::to_string(id));
  if (std::string why = action_refusal(action, job->state, job->dry_run); !why.empty())
    return fail(ErrorCode::conflict, why);
  if (from_line && action != JobAction::retry)
    return fail(ErrorCode::invalid_argument, "from_line is only for retry");
  return do_act(*job, action, from_line);
}

Result<Job> JobManager::do_act(const Job& job, JobAction action,
                               std::optional<std::int64_t> from_line) {
  const std::int64_t id = job.id;
  switch (action) {
    case JobAction::start: {
      auto r = store_.update_if(
          id, [&](const Job& j) { return action_refusal(action, j.state, j.dry_run); },
          [](Job& j) { j.start_requested = true; });
      if (r) {
        publish(JobChanged{*r, "start requested"});
        notify_runner(r->machine);
      }
      return r;
    }
    case JobAction::pause:
    case JobAction::resume: {
      const bool pause = action == JobAction::pause;
      auto r = store_.transition_from(
          id, {pause ? JobState::streaming : JobState::paused},
          pause ? JobState::paused : JobState::streaming,
          pause ? "operator paused (feed hold)" : "operator resumed (cycle start)");
      if (!r) return r;
      if (auto commands = commands_for(id))
        commands->post(pause ? StreamCommands::Kind::hold : StreamCommands::Kind::resume);
      publish(JobChanged{*r, pause ? "paused" : "resumed"});
      return r;
    }
    case JobAction::cancel: {
      auto r = store_.transition(id, JobState::cancelled, "operator cancelled", [](Job& j) {
        j.error = Error{ErrorCode::cancelled, "cancelled by the operator"};
      });
      if (!r) return r;
      {
        std::lock_guard lock(mutex_);
        if (auto it = cancel_flags_.find(id); it != cancel_flags_.end()) it->second.cancel();
      }
      // Like cncjs's force stop: feed hold, then soft reset once the motion has stopped.
      if (auto commands = commands_for(id)) commands->post(StreamCommands::Kind::abort);
      publish(JobChanged{*r, "cancelled"});
      return r;
    }
    case JobAction::retry:
      return retry(job, from_line);
    case JobAction::remove: {
      // Re-checked under the store's write lock: a worker may have taken a queued job up since.
      auto r = store_.remove(
          id, [&](const Job& j) { return action_refusal(action, j.state, j.dry_run); });
      if (!r) return r;
      std::error_code ec;
      std::filesystem::remove_all(job_dir(id), ec);
      // The job's own input goes with it; a file of POST /api/uploads stays for the jobs that
      // name its upload_id (it has a row in the store's uploads table).
      const std::filesystem::path input = r->input_file;
      if (!r->input_file.empty() && !store_.find_upload(input.stem().string()))
        std::filesystem::remove(config_.data_dir / input, ec);
      publish(JobDeleted{id});
      return r;
    }
  }
  return fail(ErrorCode::internal, "unknown action");
}

Result<Job> JobManager::retry(const Job& job, std::optional<std::int64_t> from_line) {
  const bool have_program = std::filesystem::is_regular_file(job_dir(job.id) / "program.nc");
  if (job.dry_run || !have_program) {
    if (from_line)
      return fail(ErrorCode::conflict, "this job has no program to resume from a line");
    auto r =
        store_.transition(job.id, JobState::queued, "operator retried: regenerating", [](Job& j) {
          j.error.reset();
          j.lines_sent = j.lines_acked = j.last_acked_line = 0;
          j.resume_from_line = 1;
        });
    if (r) {
      publish(JobChanged{*r, "retry"});
      enqueue_generation(job.id);
    }
    return r;
  }
  const MachineConfig* m = machine(job.machine);
  if (from_line) {
    std::ifstream in(job_dir(job.id) / "program.nc", std::ios::binary);
    std::int64_t lines = 0;
    std::string program;
    for (std::string l; std::getline(in, l);) {
      ++lines;
      program += l + "\n";
    }
    if (*from_line < 1 || *from_line > lines)
      return fail(ErrorCode::invalid_argument, "from_line " + std::to_string(*from_line) +
                                                   " is outside program.nc (1.." +
                                                   std::to_string(lines) + ")");
    // A resume the preamble cannot make safe is refused now, not when the stream starts.
    if (m)
      if (auto plan = plan_resume(program, *from_line, *m); !plan)
        return std::unexpected(plan.error());
  }
  const std::int64_t line = from_line.value_or(1);
  auto r = store_.transition(job.id, JobState::waiting,
                             "operator retried from line " + std::to_string(line), [&](Job& j) {
                               j.error.reset();
                               j.lines_sent = j.lines_acked = 0;
                               j.resume_from_line = line;
                               j.start_requested = m && m->auto_start;
                               j.finished_ms = 0;
                             });
  if (r) {
    publish(JobChanged{*r, "retry"});
    notify_runner(r->machine);
  }
  return r;
}

}  // namespace basso::server
