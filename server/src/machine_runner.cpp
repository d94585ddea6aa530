// A machine's runner: claims the next started job of its machine, streams it through the link,
// commits progress checkpoints and the final state (machine_runner.h).
#include "machine_runner.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "basso/base/file_io.h"
#include "basso/server/resume.h"

namespace basso::server {

using namespace std::chrono_literals;

namespace {

// Streamable lines (not blank, not comment-only) among program lines [1, before_line).
std::int64_t streamable_before(const std::string& text, std::int64_t before_line) {
  std::int64_t n = 0, line = 1;
  std::size_t start = 0;
  while (start < text.size() && line < before_line) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    int paren = 0;
    for (char c : std::string_view(text.data() + start, end - start)) {
      if (c == ';') break;
      if (c == '(')
        ++paren;
      else if (c == ')')
        paren = paren ? paren - 1 : 0;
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

// The oldest waiting job of `machine` the operator (or auto_start) started.
std::optional<std::int64_t> next_for(const JobStore& store, const std::string& machine) {
  std::optional<std::int64_t> oldest;
  for (const Job& j :
       store.list({.state = JobState::waiting, .machine = machine, .limit = 1 << 30}))
    if (j.start_requested) oldest = j.id;  // newest first: the last match is the oldest
  return oldest;
}

}  // namespace

MachineRunner::MachineRunner(const MachineConfig& machine,
                             Result<std::unique_ptr<MachineLink>> link, RunnerContext context)
    : machine_(machine), ctx_(std::move(context)) {
  if (link)
    link_ = std::move(*link);
  else
    link_error_ = link.error().to_string();
}

MachineRunner::~MachineRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_cv_.notify_all();
  join();
}

void MachineRunner::start() {
  thread_ = std::thread([this] { loop(); });
}

void MachineRunner::join() {
  if (thread_.joinable()) thread_.join();
}

void MachineRunner::notify() {
  {
    std::lock_guard lock(mutex_);
    wake_ = true;
  }
  wake_cv_.notify_all();
}

void MachineRunner::publish(const JobEvent& event) const {
  if (ctx_.events) ctx_.events(event);
}

void MachineRunner::stop_streaming() {
  std::shared_ptr<StreamCommands> commands;
  std::optional<std::int64_t> current;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    commands = commands_;
    current = current_;
  }
  wake_cv_.notify_all();
  if (!commands || !current) return;
  // Commit first, then act: the job is interrupted where it stands; the machine holds.
  auto job = ctx_.store.get(*current);
  if (job && (job->state == JobState::streaming || job->state == JobState::paused)) {
    auto t = ctx_.store.transition(job->id, JobState::interrupted,
                                   "daemon shutting down: feed hold at acknowledged line " +
                                       std::to_string(job->last_acked_line),
                                   [](Job& j) {
                                     j.error = Error{ErrorCode::cancelled, "daemon shut down"};
                                   });
    if (t) publish(JobChanged{*t, "shutdown"});
  }
  commands->post(StreamCommands::Kind::hold);
  commands->post(StreamCommands::Kind::abort);
}

std::shared_ptr<StreamCommands> MachineRunner::commands_for(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  return current_ == id ? commands_ : nullptr;
}

std::optional<std::int64_t> MachineRunner::current_job() const {
  std::lock_guard lock(mutex_);
  return current_;
}

std::optional<LiveStatus> MachineRunner::live(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  return current_ == id ? live_ : std::nullopt;
}

MachineStatus MachineRunner::status() const {
  if (!link_) return MachineStatus{.link = "error", .last_error = link_error_};
  return link_->status();
}

void MachineRunner::publish_machine() {
  publish(MachineChanged{&machine_, status(), current_job()});
}

void MachineRunner::loop() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_cv_.wait(lock, [&] { return stopping_ || wake_; });
      if (stopping_) return;
      wake_ = false;
    }
    std::optional<Claim> claim;
    {
      std::lock_guard act_lock(ctx_.actions_mutex);
      claim = claim_next();
    }
    if (!claim) continue;
    stream(*claim);
    publish_machine();
    notify();  // the next started job may be waiting already
  }
}

std::optional<MachineRunner::Claim> MachineRunner::claim_next() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || !link_) return std::nullopt;
  }
  const auto next = next_for(ctx_.store, machine_.name);
  if (!next) return std::nullopt;
  auto job =
      ctx_.store.transition_from(*next, {JobState::waiting}, JobState::streaming,
                                 "operator started; streaming to " + machine_.name, [](Job& j) {
                                   j.started_ms = unix_ms_now();
                                   j.lines_sent = j.lines_acked = 0;
                                   j.error.reset();
                                 });
  if (!job) return std::nullopt;
  publish(JobChanged{*job, "streaming"});
  auto failed = [&](const std::string& reason, const Error& e) {
    auto f = ctx_.store.transition(job->id, JobState::failed, reason, [&](Job& j) { j.error = e; });
    if (f) publish(JobChanged{*f, "failed"});
    notify();  // look at the next job
    return std::nullopt;
  };
  auto program =
      read_whole_file(ctx_.jobs_dir / std::to_string(job->id) / "program.nc", "job's program.nc");
  if (!program) return failed("program.nc missing", program.error());
  auto plan = plan_resume(*program, job->resume_from_line, machine_);
  if (!plan) return failed("cannot resume", plan.error());
  Claim claim{*job, std::move(plan->text), plan->preamble_lines,
              streamable_before(*program, plan->from_line), std::make_shared<StreamCommands>()};
  claim.job.resume_from_line = plan->from_line;
  std::lock_guard lock(mutex_);
  commands_ = claim.commands;
  current_ = job->id;
  live_.reset();
  return claim;
}

}  // namespace basso::server
