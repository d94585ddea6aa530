// JobManager's machine side: one runner thread per machine streams its queue.
#include <chrono>
#include <fstream>
#include <sstream>

#include "api_json.h"
#include "basso/server/job_manager.h"
#include "basso/server/resume.h"

namespace basso::server {

void JobManager::publish_machine(const Runner& runner) {
  const MachineStatus s = runner.link ? runner.link->status() : MachineStatus{.link = "error"};
  std::optional<std::int64_t> current;
  {
    std::lock_guard lock(mutex_);
    current = runner.current_job;
  }
  events_.publish("machine", machine_json(*runner.config, s, current).dump());
}

std::optional<std::int64_t> JobManager::next_for(const std::string& machine) const {
  auto waiting = store_.list({.state = JobState::waiting, .machine = machine, .limit = 1 << 30});
  std::optional<std::int64_t> oldest;
  for (const Job& j : waiting)  // newest first: the last match is the oldest
    if (j.start_requested) oldest = j.id;
  return oldest;
}

void JobManager::runner_loop(Runner& runner) {
  const std::string& name = runner.config->name;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      runner_cv_.wait_for(lock, std::chrono::milliseconds(500),
                          [&] { return stopping_ || (runner.link && next_for(name).has_value()); });
      if (stopping_) return;
    }
    std::optional<Claim> claim;
    {
      std::lock_guard act_lock(actions_mutex_);
      claim = claim_next(runner);
    }
    if (!claim) continue;
    stream_job(runner, *claim);
    publish_machine(runner);
  }
}

namespace {

std::optional<std::string> read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Streamable lines (not blank, not comment-only) among program lines [1, before_line).
std::int64_t streamable_before(const std::string& text, std::int64_t before_line) {
  std::int64_t n = 0, line = 1;
  std::size_t start = 0;
  while (start < text.size() && line < before_line) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + start, end - start);
    int paren = 0;
    for (char c : l) {
      if (c == ';') break;
      if (c == '(') ++paren;
      else if (c == ')') paren = paren ? paren - 1 : 0;
      else if (!paren && !std::isspace(static_cast<unsigned char>(c))) {
        ++n;
        break;
      }
    }
    start = end + 1;
    ++line;
  }
  return n;
}

}  // namespace

std::optional<JobManager::Claim> JobManager::claim_next(Runner& runner) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || !runner.link) return std::nullopt;
  }
  const std::string& name = runner.config->name;
  const auto next = next_for(name);
  if (!next) return std::nullopt;
  auto job = store_.transition_from(*next, {JobState::waiting}, JobState::streaming,
                                    "operator started; streaming to " + name, [](Job& j) {
                                      j.started_ms = unix_ms_now();
                                      j.lines_sent = j.lines_acked = 0;
                                      j.error.reset();
                                    });
  if (!job) return std::nullopt;
  publish_job(*job, "streaming");
  auto failed = [&](const std::string& reason, const Error& e) {
    auto f = store_.transition(job->id, JobState::failed, reason, [&](Job& j) { j.error = e; });
    if (f) publish_job(*f, "failed");
    return std::nullopt;
  };
  auto program = read_text(job_dir(job->id) / "program.nc");
  if (!program)
    return failed("program.nc missing",
                  Error{ErrorCode::file_not_found, "program.nc is missing from the job directory"});
  auto plan = plan_resume(*program, job->resume_from_line, runner.config->safe_z_mm);
  if (!plan) return failed("cannot resume", plan.error());
  Claim claim{*job, std::move(plan->text), plan->preamble_lines,
              streamable_before(*program, plan->from_line), std::make_shared<StreamCommands>()};
  claim.job.resume_from_line = plan->from_line;
  {
    std::lock_guard lock(mutex_);
    runner.commands = claim.commands;
    runner.current_job = job->id;
  }
  return claim;
}

void JobManager::stream_job(Runner& runner, const Claim& claim) {
  const Job& job = claim.job;
  const std::int64_t base_acked = claim.base_acked;
  const std::int64_t preamble = claim.preamble;
  publish_machine(runner);
  auto last_checkpoint = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  auto last_event = last_checkpoint;
  std::uint64_t bytes_reported = 0, lines_reported = 0;
  bool error_pause_reported = false;
  const std::int64_t id = job.id;
  const std::int64_t from_line = job.resume_from_line;
  auto to_job = [&](Job& j, const LinkProgress& p) {
    j.lines_sent = base_acked + std::max<std::int64_t>(0, p.lines_sent - preamble);
    j.lines_acked = base_acked + std::max<std::int64_t>(0, p.lines_acked - preamble);
    if (p.last_acked_source_line > preamble)
      j.last_acked_line = from_line + (p.last_acked_source_line - preamble - 1);
  };
  auto on_progress = [&](const LinkProgress& p) {
    metrics_.add_stream_bytes(p.bytes_sent - std::min(p.bytes_sent, bytes_reported));
    bytes_reported = std::max(bytes_reported, p.bytes_sent);
    const auto acked = static_cast<std::uint64_t>(std::max<std::int64_t>(0, p.lines_acked));
    metrics_.add_stream_lines(acked - std::min(acked, lines_reported));
    lines_reported = std::max(lines_reported, acked);
    std::optional<double> remaining = p.remaining_seconds;
    if (!remaining && job.estimated_seconds > 0 && job.lines_total > 0) {
      // The planner's machine time left, by lines; a simulated machine runs sim_speedup faster.
      const double left = 1.0 - static_cast<double>(base_acked + std::max<std::int64_t>(0, p.lines_acked - preamble)) /
                                    static_cast<double>(job.lines_total);
      const double speed = runner.config->transport.kind == TransportKind::sim ? runner.config->transport.sim_speedup : 1.0;
      remaining = std::max(0.0, left) * job.estimated_seconds / speed;
    }
    {
      std::lock_guard lock(mutex_);
      live_[id] = LiveStatus{remaining, p.machine_state};
    }
    if (p.paused_by_error && !error_pause_reported) {
      // GRBL answered error:N: the streamer has held the machine. Surface it as paused so the
      // operator can resume (continue with the next line) or cancel.
      error_pause_reported = true;
      const std::string why = p.fault ? p.fault->to_string() : "the controller rejected a line";
      auto t = store_.transition_from(id, {JobState::streaming}, JobState::paused, "controller error: " + why,
                                      [&](Job& j) {
                                        to_job(j, p);
                                        j.warnings.push_back("paused on a controller error: " + why);
                                        j.error = p.fault;  // controller_error; line of program.nc:
                                        if (j.error->line > preamble)
                                          j.error->line = static_cast<int>(from_line + (j.error->line - preamble - 1));
                                      });
      if (t) publish_job(*t, "controller error");
    }
    if (!p.paused_by_error && error_pause_reported) {  // resumed past the line: no longer in error
      (void)store_.update(id, [](Job& j) {
        if (j.state == JobState::streaming && j.error && j.error->code == ErrorCode::controller_error) j.error.reset();
      });
    }
    if (!p.paused_by_error) error_pause_reported = false;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_checkpoint >= std::chrono::milliseconds(500)) {  // progress checkpoint
      last_checkpoint = now;
      (void)store_.update(id, [&](Job& j) { to_job(j, p); });
    }
    if (now - last_event >= std::chrono::milliseconds(250)) {  // throttled progress event
      last_event = now;
      Job j = store_.get(id).value_or(job);
      to_job(j, p);
      LinkProgress shown = p;
      shown.remaining_seconds = remaining;
      events_.publish("progress", progress_event_json(j, shown));
      publish_machine(runner);  // live position and controller state (throttled with progress)
    }
  };
  StreamOutcome outcome = runner.link->stream(claim.text, *claim.commands, on_progress);
  // Release under the actions lock: no action sees the job streaming without commands to reach it.
  std::lock_guard act_lock(actions_mutex_);
  {
    std::lock_guard lock(mutex_);
    runner.commands.reset();
    runner.current_job.reset();
    live_.erase(id);
  }
  auto current = store_.get(id);
  if (!current) return;  // deleted
  Job final_job = *current;
  to_job(final_job, outcome.progress);
  finish_stream(final_job, outcome);
}

void JobManager::finish_stream(const Job& job, const StreamOutcome& outcome) {
  auto keep_progress = [&](Job& j) {
    j.lines_sent = job.lines_sent;
    j.lines_acked = job.lines_acked;
    j.last_acked_line = job.last_acked_line;
    if (outcome.error) j.error = outcome.error;
  };
  if (job.state != JobState::streaming && job.state != JobState::paused) {
    (void)store_.update(job.id, [&](Job& j) {  // cancelled / interrupted: keep the final counters
      j.lines_sent = job.lines_sent;
      j.lines_acked = job.lines_acked;
      j.last_acked_line = job.last_acked_line;
    });
    return;
  }
  JobState to = JobState::done;
  std::string reason = "every line acknowledged";
  switch (outcome.end) {
    case StreamEnd::done: break;
    case StreamEnd::failed: to = JobState::failed; reason = "stream failed"; break;
    case StreamEnd::aborted: to = JobState::cancelled; reason = "stream aborted"; break;
    case StreamEnd::interrupted: to = JobState::interrupted; reason = "link lost"; break;
  }
  if (outcome.error) reason += ": " + outcome.error->message;
  auto t = store_.transition(job.id, to, reason, keep_progress);
  if (t) publish_job(*t, reason);
}

}  // namespace basso::server
