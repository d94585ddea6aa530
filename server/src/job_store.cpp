// The parts of JobStore (job_store.h) both backends share: the lifecycle checks and stamps.
#include "basso/server/job_store.h"

#include <algorithm>
#include <chrono>

namespace basso::server {

std::int64_t unix_ms_now() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

std::string transition_refusal(const Job& j, JobState to) {
  if (allowed_transition(j.state, to)) return {};
  return "job " + std::to_string(j.id) + " is " + std::string(to_string(j.state)) +
         ", cannot become " + std::string(to_string(to));
}

void apply_change(Job& job, std::optional<JobState> to) {
  job.updated_ms = unix_ms_now();
  if (!to) return;
  job.state = *to;
  if (is_terminal(*to) || (*to == JobState::ready && job.dry_run)) job.finished_ms = job.updated_ms;
}

Result<Job> JobStore::transition(std::int64_t id, JobState to, const std::string& reason,
                                 const std::function<void(Job&)>& mutate) {
  return commit_change(
      id, to, reason, [to](const Job& j) { return transition_refusal(j, to); }, mutate);
}

Result<Job> JobStore::transition_from(std::int64_t id, std::initializer_list<JobState> from_states,
                                      JobState to, const std::string& reason,
                                      const std::function<void(Job&)>& mutate) {
  std::vector<JobState> from(from_states);
  return commit_change(
      id, to, reason,
      [to, from](const Job& j) {
        if (std::find(from.begin(), from.end(), j.state) == from.end())
          return "job " + std::to_string(j.id) + " is " + std::string(to_string(j.state)) +
                 ", cannot become " + std::string(to_string(to));
        return transition_refusal(j, to);
      },
      mutate);
}

Result<Job> JobStore::update(std::int64_t id, const std::function<void(Job&)>& mutate) {
  return commit_change(id, std::nullopt, "", {}, mutate);
}

Result<Job> JobStore::update_if(std::int64_t id, const Refusal& refusal,
                                const std::function<void(Job&)>& mutate) {
  return commit_change(id, std::nullopt, "", refusal, mutate);
}

Result<std::optional<Recovered>> JobStore::recover_one(const Job& j) {
  std::optional<JobState> to;
  std::string reason;
  if (j.state == JobState::generating) {
    to = JobState::queued;
    reason = "daemon restarted during generation: regenerating";
  } else if (j.state == JobState::streaming || j.state == JobState::paused) {
    to = JobState::interrupted;
    reason = "daemon stopped while " + std::string(to_string(j.state)) + " at acknowledged line " +
             std::to_string(j.lines_acked) + "; machine position may be lost";
  }
  if (!to) return std::optional<Recovered>{};
  auto r = transition(j.id, *to, reason, [&](Job& job) {
    if (*to == JobState::interrupted) job.error = Error{ErrorCode::connection_lost, reason};
  });
  if (!r) return std::unexpected(r.error());
  return std::optional<Recovered>{Recovered{j.id, j.state, *to}};
}

}  // namespace basso::server
