// A machine runner's stream of one claimed job: the link's progress → committed checkpoints
// (every 500 ms), throttled events (every 250 ms), paused on a controller error, the final state.
#include <algorithm>

#include "machine_runner.h"

namespace basso::server {

using namespace std::chrono_literals;

namespace {

// Maps the link's counters (over preamble + program tail) onto the job's (over program.nc).
struct JobCounters {
  std::int64_t base_acked = 0;  // streamable program lines before the resume line
  std::int64_t preamble = 0;    // streamable preamble lines the link counts first
  std::int64_t from_line = 1;   // program.nc line the streamed tail starts at

  std::int64_t program_lines(std::int64_t link_lines) const {
    return base_acked + std::max<std::int64_t>(0, link_lines - preamble);
  }
  void apply(Job& j, const LinkProgress& p) const {
    j.lines_sent = program_lines(p.lines_sent);
    j.lines_acked = program_lines(p.lines_acked);
    if (p.last_acked_source_line > preamble)
      j.last_acked_line = program_line(p.last_acked_source_line);
  }
  // The program.nc line of a line of the streamed text (preamble lines map to nothing: 0).
  std::int64_t program_line(std::int64_t text_line) const {
    return text_line > preamble ? from_line + (text_line - preamble - 1) : 0;
  }
};

}  // namespace

void MachineRunner::stream(const Claim& claim) {
  const Job& job = claim.job;
  const std::int64_t id = job.id;
  const JobCounters counters{claim.base_acked, claim.preamble, job.resume_from_line};
  publish_machine();
  auto last_checkpoint = ctx_.clock.now() - 1s;
  auto last_event = last_checkpoint;
  std::uint64_t bytes_reported = 0, lines_reported = 0;
  bool error_pause_reported = false;
  const double speed =
      machine_.transport.kind == TransportKind::sim ? machine_.transport.sim_speedup : 1.0;
  auto on_progress = [&](const LinkProgress& p) {
    ctx_.metrics.add_stream_bytes(p.bytes_sent - std::min(p.bytes_sent, bytes_reported));
    bytes_reported = std::max(bytes_reported, p.bytes_sent);
    const auto acked = static_cast<std::uint64_t>(std::max<std::int64_t>(0, p.lines_acked));
    ctx_.metrics.add_stream_lines(acked - std::min(acked, lines_reported));
    lines_reported = std::max(lines_reported, acked);
    std::optional<double> remaining = p.remaining_seconds;
    if (!remaining && job.estimated_seconds > 0 && job.lines_total > 0) {
      // The planner's machine time left, by lines; a simulated machine runs sim_speedup faster.
      const double done = static_cast<double>(counters.program_lines(p.lines_acked)) /
                          static_cast<double>(job.lines_total);
      remaining = std::max(0.0, 1.0 - done) * job.estimated_seconds / speed;
    }
    {
      std::lock_guard lock(mutex_);
      live_ = LiveStatus{remaining, p.machine_state};
    }
    if (p.paused_by_error && !error_pause_reported) {
      // The controller rejected a line: the streamer has held the machine. Surface it as paused
      // so the operator can resume (continue with the next line) or cancel.
      error_pause_reported = true;
      const std::string why = p.fault ? p.fault->to_string() : "the controller rejected a line";
      auto t = ctx_.store.transition_from(
          id, {JobState::streaming}, JobState::paused, "controller error: " + why, [&](Job& j) {
            counters.apply(j, p);
            j.warnings.push_back("paused on a controller error: " + why);
            j.error = p.fault;  // controller_error; line of program.nc:
            if (j.error->line > counters.preamble)
              j.error->line = static_cast<int>(counters.program_line(j.error->line));
          });
      if (t) publish(JobChanged{*t, "controller error"});
    }
    if (!p.paused_by_error && error_pause_reported) {  // resumed past the line: no longer in error
      (void)ctx_.store.update(id, [](Job& j) {
        if (j.state == JobState::streaming && j.error &&
            j.error->code == ErrorCode::controller_error)
          j.error.reset();
      });
      error_pause_reported = false;
    }
    const auto now = ctx_.clock.now();
    if (now - last_checkpoint >= 500ms) {  // progress checkpoint: a SIGKILL loses at most this
      last_checkpoint = now;
      (void)ctx_.store.update(id, [&](Job& j) { counters.apply(j, p); });
    }
    if (now - last_event >= 250ms) {  // throttled progress event
      last_event = now;
      Job j = ctx_.store.get(id).value_or(job);
      counters.apply(j, p);
      LinkProgress shown = p;
      shown.remaining_seconds = remaining;
      publish(JobProgress{j, shown});
      publish_machine();  // live position and controller state (throttled with progress)
    }
  };
  const StreamOutcome outcome = link_->stream(claim.text, *claim.commands, on_progress);
  // Release under the actions lock: no action sees the job streaming without commands to reach it.
  std::lock_guard act_lock(ctx_.actions_mutex);
  {
    std::lock_guard lock(mutex_);
    commands_.reset();
    current_.reset();
    live_.reset();
  }
  auto current = ctx_.store.get(id);
  if (!current) return;  // cannot happen: a streaming job cannot be deleted
  Job final_job = *current;
  counters.apply(final_job, outcome.progress);
  finish(final_job, outcome);
}

void MachineRunner::finish(const Job& job, const StreamOutcome& outcome) {
  auto keep_progress = [&](Job& j) {
    j.lines_sent = job.lines_sent;
    j.lines_acked = job.lines_acked;
    j.last_acked_line = job.last_acked_line;
  };
  if (job.state != JobState::streaming && job.state != JobState::paused) {
    (void)ctx_.store.update(job.id,
                            keep_progress);  // cancelled / interrupted: keep the final counters
    return;
  }
  JobState to = JobState::done;
  std::string reason = "every line acknowledged";
  switch (outcome.end) {
    case StreamEnd::done:
      break;
    case StreamEnd::failed:
      to = JobState::failed;
      reason = "stream failed";
      break;
    case StreamEnd::aborted:
      to = JobState::cancelled;
      reason = "stream aborted";
      break;
    case StreamEnd::interrupted:
      to = JobState::interrupted;
      reason = "link lost";
      break;
  }
  if (outcome.error) reason += ": " + outcome.error->message;
  auto t = ctx_.store.transition(job.id, to, reason, [&](Job& j) {
    keep_progress(j);
    if (outcome.error) j.error = outcome.error;
  });
  if (t) publish(JobChanged{*t, reason});
}

}  // namespace basso::server
