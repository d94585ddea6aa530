// JobManager across nodes (docs/scale-out.md): operator actions for a machine another node owns
// go through the store's commands table; this node's command loop carries out the ones for its
// machines. Nodes never call each other.
#include <algorithm>
#include <chrono>
#include <thread>

#include "basso/server/job_manager.h"
#include "machine_runner.h"

namespace basso::server {

using namespace std::chrono_literals;

namespace {

// The actions only the node with the machine's port can carry out (its runner streams the job).
bool needs_owner(JobAction a) {
  return a == JobAction::start || a == JobAction::pause || a == JobAction::resume ||
         a == JobAction::cancel;
}

std::optional<JobAction> action_named(const std::string& name) {
  for (JobAction a : {JobAction::start, JobAction::pause, JobAction::resume, JobAction::cancel})
    if (to_string(a) == name) return a;
  return std::nullopt;
}

}  // namespace

Result<ActOutcome> JobManager::request(std::int64_t id, JobAction action,
                                       std::optional<std::int64_t> from_line) {
  const auto local = [&]() -> Result<ActOutcome> {
    auto r = act(id, action, from_line);
    if (!r) return std::unexpected(r.error());
    return ActOutcome{*r, 0, config_.node_name, false};
  };
  if (!store_.shared() || !needs_owner(action) || from_line) return local();
  auto job = store_.get(id);
  if (!job || job->machine.empty() || machine(job->machine)) return local();
  std::string owner;
  for (const auto& m : store_.machine_owners())
    if (m.machine == job->machine) owner = m.node;
  if (owner.empty() || owner == config_.node_name) return local();
  // The owner's refusal would say the same; saying it here spares a round trip.
  if (std::string why = action_refusal(action, job->state, job->dry_run); !why.empty())
    return fail(ErrorCode::conflict, why);
  auto sent = store_.send_command(
      {0, owner, id, std::string(to_string(action)), config_.node_name, "pending", std::nullopt});
  if (!sent) return std::unexpected(sent.error());
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.store.command_wait_ms);
  auto pause = 1ms;
  for (;;) {
    auto c = store_.command(*sent);
    if (c && (c->state == "done" || c->state == "failed")) {
      if (c->error) return std::unexpected(*c->error);
      auto now = store_.get(id);
      if (!now) return fail(ErrorCode::not_found, "no job " + std::to_string(id));
      return ActOutcome{*now, *sent, owner, false};
    }
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(pause);
    pause = std::min<std::chrono::milliseconds>(pause * 2, 20ms);
  }
  // Not answered in time: never carried out later, unless the owner is at it already.
  auto expired = store_.expire_command(*sent);
  if (!expired) return std::unexpected(expired.error());
  if (*expired)
    return fail(ErrorCode::timeout, "node " + owner + " (owner of machine '" + job->machine +
                                        "') did not take the " + std::string(to_string(action)) +
                                        " up within " +
                                        std::to_string(config_.store.command_wait_ms) +
                                        " ms (store.command_wait_ms); nothing was done");
  auto now = store_.get(id);
  return ActOutcome{now.value_or(*job), *sent, owner, true};
}

void JobManager::wake_commands() {
  {
    std::lock_guard lock(mutex_);
    command_wake_ = true;
  }
  command_cv_.notify_all();
}

// Woken by NOTIFY (PgEventLog), else every 500 ms: this node's commands, then every runner
// looks for a started waiting job (another node may have generated or started it).
void JobManager::command_loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    command_cv_.wait_for(lock, 500ms, [this] { return stopping_ || command_wake_; });
    if (stopping_) return;
    command_wake_ = false;
    lock.unlock();
    run_commands();
    for (auto& [name, r] : runners_) r->notify();
    lock.lock();
  }
}

void JobManager::run_commands() {
  for (const Command& c : store_.take_commands()) {
    std::optional<Error> error;
    if (auto a = action_named(c.action)) {
      if (auto r = act(c.job_id, *a); !r) error = r.error();
    } else {
      error = Error{ErrorCode::invalid_argument, "unknown command '" + c.action + "'"};
    }
    (void)store_.finish_command(c.id, error);
  }
}

// A node frozen longer than dead_after_leases finds its stream interrupted by another node: the
// store says the job is over, so the machine must not go on alone (feed hold, soft reset).
void JobManager::stop_streams_ended_elsewhere() {
  std::lock_guard act_lock(actions_mutex_);
  for (auto& [name, r] : runners_) {
    const auto id = r->current_job();
    if (!id) continue;
    const auto job = store_.get(*id);
    if (job && job->state != JobState::streaming && job->state != JobState::paused)
      if (auto commands = r->commands_for(*id)) commands->post(StreamCommands::Kind::abort);
  }
}

}  // namespace basso::server
