#pragma once
// The job store: the daemon's one seam to its database. Two backends implement it:
// - SQLite (JobStore::open): WAL mode in the data directory, an in-memory copy answers reads
//   (status GETs never touch the disk); one node.
// - PostgreSQL (open_postgres, pg_job_store.cpp): several bassod nodes share one queue and
//   one machine registry (docs/scale-out.md); every read goes to the server.
//
// Contract: every state change is committed — job row and transition row in one transaction —
// before the call returns, and callers act on a transition only after it returned success. A
// SIGKILL at any point therefore leaves the database at the last committed transition.
//
// Generation claims (both backends): claim_generation moves the oldest queued job to
// generating under a lease (node, expiry); finish_generation commits the result only while that
// node still holds an unexpired lease, so a late or partitioned worker never overwrites; an
// expired lease puts the job back to queued (requeue_expired_leases). Thread-safe.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "basso/server/job.h"

namespace basso::server {

struct Transition {
  std::int64_t job_id = 0;
  std::string from, to;  // state names; from is "" for the creation
  std::int64_t at_ms = 0;
  std::string reason;
};

struct JobQuery {
  std::optional<JobState> state;
  std::string machine;  // "" = any
  int limit = 50;       // 1..1000
  int offset = 0;       // >= 0
};

// What recovery did to one job on start.
struct Recovered {
  std::int64_t job_id = 0;
  JobState from = JobState::queued, to = JobState::queued;
};

// Stored raw upload (POST /api/uploads) that a later JSON job can reference.
struct Upload {
  std::string id;    // random hex
  std::string path;  // under the data dir
  InputKind kind = InputKind::image;
  std::string extension;  // ".png", ".nc", ...
  std::int64_t bytes = 0;
};

// An operator action stored for the node that owns the job's machine (docs/scale-out.md).
struct Command {
  std::int64_t id = 0;
  std::string node;  // the owner, who carries it out
  std::int64_t job_id = 0;
  std::string action;          // "start", "pause", "resume", "cancel"
  std::string from_node;       // who stored it
  std::string state;           // "pending", "running", "done", "failed", "expired"
  std::optional<Error> error;  // failed: the owner's refusal
};

// A machine of the registry, with its owning node and that node's last heartbeat.
struct MachineOwner {
  std::string machine, node;
  std::int64_t heartbeat_ms = 0;  // Unix ms, the database's clock
};

class JobStore {
 public:
  // Opens or creates the SQLite store `db_path` (WAL mode) and loads all jobs.
  static Result<std::unique_ptr<JobStore>> open(const std::filesystem::path& db_path);
  virtual ~JobStore() = default;
  JobStore() = default;
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts `job` (id assigned, created/updated stamped) with a creation transition.
  virtual Result<Job> create(Job job, const std::string& reason) = 0;
  virtual std::optional<Job> get(std::int64_t id) const = 0;
  // Newest first.
  virtual std::vector<Job> list(const JobQuery& query) const = 0;
  // Moves the job to `to` if allowed_transition says so; `mutate` may change other fields in the
  // same transaction. conflict (with the current state) when not allowed, not_found when absent.
  Result<Job> transition(std::int64_t id, JobState to, const std::string& reason,
                         const std::function<void(Job&)>& mutate = {});
  // Same, but only from one of `from_states` (atomic check-and-set for the scheduler).
  Result<Job> transition_from(std::int64_t id, std::initializer_list<JobState> from_states,
                              JobState to, const std::string& reason,
                              const std::function<void(Job&)>& mutate = {});
  // Changes non-state fields (progress checkpoints, start_requested, timings).
  Result<Job> update(std::int64_t id, const std::function<void(Job&)>& mutate);
  // "" = go ahead; else why not (the conflict's message). Evaluated under the store's write lock
  // (SQLite) or the row lock (PostgreSQL), so the check and the change are one step against
  // every other writer (issue #10).
  using Refusal = std::function<std::string(const Job&)>;
  // update() only when `refusal` says nothing against the job as it is now.
  Result<Job> update_if(std::int64_t id, const Refusal& refusal,
                        const std::function<void(Job&)>& mutate);
  // Deletes the job and its transitions in one transaction, only when `refusal` (if given) says
  // nothing against it; returns the job as it was.
  virtual Result<Job> remove(std::int64_t id, const Refusal& refusal = {}) = 0;
  virtual std::vector<Transition> transitions(std::int64_t id) const = 0;
  virtual std::map<JobState, int> count_by_state() const = 0;
  virtual int count_live() const = 0;  // jobs not in a terminal state (and not dry-run ready)

  // Crash recovery, run once at start: generating → queued ("regenerate"), streaming/paused →
  // interrupted (lines_acked kept as the last acknowledged line). On PostgreSQL only this
  // node's work: its own or expired leases, and jobs of the machines it owns (join()).
  virtual Result<std::vector<Recovered>> recover() = 0;

  virtual Result<void> add_upload(const Upload& upload) = 0;
  virtual std::optional<Upload> find_upload(const std::string& id) const = 0;

  // --- several nodes (meaningful on PostgreSQL; SQLite is the only node) ---
  // True when other processes share this store (the worker pool then claims from it).
  virtual bool shared() const = 0;
  // Registers this node (heartbeat now) and makes it the owner of `machines`.
  virtual Result<void> join(const std::vector<std::string>& machines) = 0;
  // Refreshes this node's heartbeat.
  virtual Result<void> heartbeat() = 0;
  // The oldest queued job, moved to generating under a lease of `node` for `lease_ms`;
  // nullopt when none is queued (or all are claimed by other nodes right now).
  virtual Result<std::optional<Job>> claim_generation(const std::string& node,
                                                      std::int64_t lease_ms) = 0;
  // Extends the lease; conflict when `node` no longer holds it.
  virtual Result<void> renew_lease(std::int64_t id, const std::string& node,
                                   std::int64_t lease_ms) = 0;
  // Commits the end of a generation (ready / failed / queued) only while `node` holds an
  // unexpired lease on the job; conflict ("lease lost") otherwise. Clears the lease.
  virtual Result<Job> finish_generation(std::int64_t id, const std::string& node, JobState to,
                                        const std::string& reason,
                                        const std::function<void(Job&)>& mutate = {}) = 0;
  // Generating jobs whose lease expired go back to queued; returns how many.
  virtual Result<int> requeue_expired_leases() = 0;
  // Streaming/paused jobs on machines owned by another node whose heartbeat is older than
  // `silent_ms` become interrupted (never resumed by themselves); the jobs as committed.
  virtual Result<std::vector<Job>> interrupt_dead_nodes(std::int64_t silent_ms) {
    (void)silent_ms;
    return std::vector<Job>{};  // one node: nobody else to die
  }

  // --- operator commands between nodes (PostgreSQL; one node never needs them) ---
  // Every machine of the registry (empty on one node: its config is the registry).
  virtual std::vector<MachineOwner> machine_owners() const { return {}; }
  // Stores `command` (state pending) for command.node and wakes that node; the command's id.
  virtual Result<std::int64_t> send_command(const Command& command) {
    (void)command;
    return fail(ErrorCode::unsupported, "one node: operator actions are carried out at once");
  }
  // This node's pending commands, oldest first, now marked running.
  virtual std::vector<Command> take_commands() { return {}; }
  // The owner's outcome: done, or failed with `error`.
  virtual Result<void> finish_command(std::int64_t id, const std::optional<Error>& error) {
    (void)id, (void)error;
    return {};
  }
  // A pending command not taken up becomes expired (never carried out later); false when the
  // owner took it already.
  virtual Result<bool> expire_command(std::int64_t id) {
    (void)id;
    return false;
  }
  virtual std::optional<Command> command(std::int64_t id) const {
    (void)id;
    return std::nullopt;
  }

 protected:
  // Recovery of one job as recover() describes it; nullopt when its state needs none.
  Result<std::optional<Recovered>> recover_one(const Job& job);
  // One committed change: under the store's write lock / row lock, `refusal` (if any) is asked,
  // `mutate` applied, the state moved to `to` (if any) and a transition row written.
  virtual Result<Job> commit_change(std::int64_t id, std::optional<JobState> to,
                                    const std::string& reason, const Refusal& refusal,
                                    const std::function<void(Job&)>& mutate) = 0;
};

// Connects to PostgreSQL at `url` (a libpq URI) as node `node` and creates the schema if absent.
Result<std::unique_ptr<JobStore>> open_postgres(const std::string& url, const std::string& node);

// "" = the refusal of a move the lifecycle does not allow (shared by both backends).
std::string transition_refusal(const Job& job, JobState to);
// Stamps updated_ms, moves the state and stamps finished_ms where the move ends the job.
void apply_change(Job& job, std::optional<JobState> to);

std::int64_t unix_ms_now();

}  // namespace basso::server
