#include "basso/server/job.h"

#include <array>

namespace basso::server {

namespace {
constexpr std::array<std::string_view, job_state_count> state_names = {
    "queued", "generating", "ready",  "waiting",   "streaming",
    "paused", "done",       "failed", "cancelled", "interrupted"};
}

std::string_view to_string(JobState state) { return state_names[static_cast<int>(state)]; }

std::optional<JobState> job_state_from(std::string_view text) {
  for (int i = 0; i < job_state_count; ++i)
    if (state_names[i] == text) return static_cast<JobState>(i);
  return std::nullopt;
}

bool is_terminal(JobState s) {
  return s == JobState::done || s == JobState::failed || s == JobState::cancelled ||
         s == JobState::interrupted;
}

bool allowed_transition(JobState from, JobState to) {
  using S = JobState;
  switch (from) {
    case S::queued:
      return to == S::generating || to == S::cancelled || to == S::failed;
    case S::generating:
      return to == S::ready || to == S::failed || to == S::cancelled || to == S::queued;
    case S::ready:
      return to == S::waiting || to == S::cancelled;
    case S::waiting:
      return to == S::streaming || to == S::cancelled || to == S::failed;
    case S::streaming:
      return to == S::paused || to == S::done || to == S::failed || to == S::cancelled ||
             to == S::interrupted;
    case S::paused:
      return to == S::streaming || to == S::cancelled || to == S::failed || to == S::interrupted;
    case S::done:
    case S::failed:
    case S::cancelled:
    case S::interrupted:
      return to == S::queued || to == S::waiting;
  }
  return false;
}

std::string_view to_string(JobAction action) {
  switch (action) {
    case JobAction::start:
      return "start";
    case JobAction::pause:
      return "pause";
    case JobAction::resume:
      return "resume";
    case JobAction::cancel:
      return "cancel";
    case JobAction::retry:
      return "retry";
    case JobAction::remove:
      return "delete";
  }
  return "start";
}

std::string action_refusal(JobAction action, JobState s, bool dry_run) {
  using S = JobState;
  const std::string in = " a job that is " + std::string(to_string(s));
  switch (action) {
    case JobAction::start:
      if (dry_run) return "cannot start a dry-run job: it stops at ready";
      if (s == S::waiting || s == S::queued || s == S::generating || s == S::ready) return {};
      return "cannot start" + in + " (only queued, generating, ready or waiting jobs)";
    case JobAction::pause:
      return s == S::streaming ? std::string{} : "cannot pause" + in + " (only streaming jobs)";
    case JobAction::resume:
      return s == S::paused ? std::string{} : "cannot resume" + in + " (only paused jobs)";
    case JobAction::cancel:
      return is_terminal(s) || (dry_run && s == S::ready)
                 ? "cannot cancel" + in + ": it is finished"
                 : std::string{};
    case JobAction::retry:
      return is_terminal(s)
                 ? std::string{}
                 : "cannot retry" + in + " (only done, failed, cancelled or interrupted jobs)";
    case JobAction::remove:
      return s == S::generating || s == S::streaming || s == S::paused
                 ? "cannot delete" + in + ": cancel it first"
                 : std::string{};
  }
  return "unknown action";
}

double Job::progress_percent() const {
  if (state == JobState::done) return 100.0;
  if (lines_total <= 0) return 0.0;
  return 100.0 * static_cast<double>(lines_acked) / static_cast<double>(lines_total);
}

}  // namespace basso::server
