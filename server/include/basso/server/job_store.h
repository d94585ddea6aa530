#pragma once
// The job store: SQLite (WAL mode) in the data directory holds jobs, their transitions and
// progress checkpoints; an in-memory copy answers reads (status GETs never touch the disk).
//
// Contract: every state change is committed — job row and transition row in one transaction —
// before the call returns, and callers act on a transition only after it returned success. A
// SIGKILL at any point therefore leaves the database at the last committed transition.
// Thread-safe.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "basso/server/job.h"

struct sqlite3;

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

class JobStore {
 public:
  // Opens or creates `db_path` (WAL mode) and loads all jobs.
  static Result<std::unique_ptr<JobStore>> open(const std::filesystem::path& db_path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts `job` (id assigned, created/updated stamped) with a creation transition.
  Result<Job> create(Job job, const std::string& reason);
  std::optional<Job> get(std::int64_t id) const;
  // Newest first.
  std::vector<Job> list(const JobQuery& query) const;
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
  // "" = go ahead; else why not (the conflict's message). Evaluated under the store's write lock,
  // so the check and the change are one step against every other writer (issue #10).
  using Refusal = std::function<std::string(const Job&)>;
  // update() only when `refusal` says nothing against the job as it is now.
  Result<Job> update_if(std::int64_t id, const Refusal& refusal,
                        const std::function<void(Job&)>& mutate);
  // Deletes the job and its transitions in one transaction, only when `refusal` (if given) says
  // nothing against it; returns the job as it was.
  Result<Job> remove(std::int64_t id, const Refusal& refusal = {});
  std::vector<Transition> transitions(std::int64_t id) const;
  std::map<JobState, int> count_by_state() const;
  int count_live() const;  // jobs not in a terminal state (and not dry-run ready)

  // Crash recovery, run once at start: generating → queued ("regenerate"), streaming/paused →
  // interrupted (lines_acked kept as the last acknowledged line).
  Result<std::vector<Recovered>> recover();

  Result<void> add_upload(const Upload& upload);
  std::optional<Upload> find_upload(const std::string& id) const;

 private:
  explicit JobStore(sqlite3* db);
  Result<void> exec(const std::string& sql);
  Result<void> write_job(const Job& job, bool insert);
  Result<void> write_transition(const Transition& t);
  Result<void> load_all();
  Result<Job> commit_change(std::int64_t id, std::optional<JobState> to, const std::string& reason,
                            const Refusal& refusal, const std::function<void(Job&)>& mutate);

  sqlite3* db_ = nullptr;
  // Lock order: write_mutex_ before cache_mutex_; callers may hold their own locks (the job
  // manager's) but the store never calls out while holding these.
  mutable std::mutex write_mutex_;         // one writer at a time (SQLite connection)
  mutable std::shared_mutex cache_mutex_;  // readers of jobs_
  std::map<std::int64_t, Job> jobs_;
};

std::int64_t unix_ms_now();

}  // namespace basso::server
