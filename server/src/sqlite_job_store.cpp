// The SQLite backend of JobStore (job_store.h): one node, WAL mode, an in-memory copy for reads.
#include <algorithm>
#include <mutex>
#include <shared_mutex>

#include "basso/server/job_store.h"
#include "job_row.h"

#include <sqlite3.h>

namespace basso::server {
namespace {

constexpr const char* schema = R"SQL(
CREATE TABLE IF NOT EXISTS jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, machine TEXT NOT NULL,
  state TEXT NOT NULL, input_kind TEXT NOT NULL, input_file TEXT NOT NULL, spec_json TEXT NOT NULL,
  dry_run INTEGER NOT NULL, start_requested INTEGER NOT NULL,
  created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL, started_ms INTEGER NOT NULL,
  finished_ms INTEGER NOT NULL, lines_total INTEGER NOT NULL, lines_sent INTEGER NOT NULL,
  lines_acked INTEGER NOT NULL, last_acked_line INTEGER NOT NULL, resume_from_line INTEGER NOT NULL, estimated_seconds REAL NOT NULL,
  stage_timings TEXT NOT NULL, warnings TEXT NOT NULL,
  error_code TEXT, error_message TEXT, error_field TEXT);
CREATE TABLE IF NOT EXISTS transitions (
  seq INTEGER PRIMARY KEY AUTOINCREMENT, job_id INTEGER NOT NULL, from_state TEXT NOT NULL,
  to_state TEXT NOT NULL, at_ms INTEGER NOT NULL, reason TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS transitions_job ON transitions(job_id);
CREATE TABLE IF NOT EXISTS uploads (
  id TEXT PRIMARY KEY, path TEXT NOT NULL, kind TEXT NOT NULL, extension TEXT NOT NULL,
  bytes INTEGER NOT NULL);
)SQL";

// RAII prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK; }
  void bind(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bind_null(int i) { sqlite3_bind_null(stmt_, i); }
  void bind(int i, const job_row::Value& v) {
    if (const auto* t = std::get_if<std::string>(&v))
      bind(i, *t);
    else if (const auto* n = std::get_if<std::int64_t>(&v))
      bind(i, *n);
    else if (const auto* d = std::get_if<double>(&v))
      bind(i, *d);
    else
      bind_null(i);
  }
  int step() { return sqlite3_step(stmt_); }
  std::int64_t int64(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::string text(int c) const {
    auto p = sqlite3_column_text(stmt_, c);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
  }
  bool null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

std::unexpected<Error> db_error(sqlite3* db, const std::string& what) {
  return fail(ErrorCode::io_error, what + ": " + sqlite3_errmsg(db));
}

// job_row::read reads the statement's current row.
Job read_job(const Statement& s) { return job_row::read(s); }

class SqliteJobStore final : public JobStore {
 public:
  explicit SqliteJobStore(sqlite3* db) : db_(db) {}
  ~SqliteJobStore() override { sqlite3_close(db_); }

  Result<Job> create(Job job, const std::string& reason) override;
  std::optional<Job> get(std::int64_t id) const override;
  std::vector<Job> list(const JobQuery& query) const override;
  Result<Job> remove(std::int64_t id, const Refusal& refusal) override;
  std::vector<Transition> transitions(std::int64_t id) const override;
  std::map<JobState, int> count_by_state() const override;
  int count_live() const override;
  Result<std::vector<Recovered>> recover() override;
  Result<void> add_upload(const Upload& upload) override;
  std::optional<Upload> find_upload(const std::string& id) const override;

  bool shared() const override { return false; }
  // One node: nothing to register, and no other node to see a heartbeat.
  Result<void> join(const std::vector<std::string>&) override { return {}; }
  Result<void> heartbeat() override { return {}; }
  Result<std::optional<Job>> claim_generation(const std::string& node,
                                              std::int64_t lease_ms) override;
  Result<void> renew_lease(std::int64_t id, const std::string& node,
                           std::int64_t lease_ms) override;
  Result<Job> finish_generation(std::int64_t id, const std::string& node, JobState to,
                                const std::string& reason,
                                const std::function<void(Job&)>& mutate) override;
  Result<int> requeue_expired_leases() override;

  Result<void> exec(const std::string& sql);
  Result<void> load_all();

 protected:
  Result<Job> commit_change(std::int64_t id, std::optional<JobState> to, const std::string& reason,
                            const Refusal& refusal,
                            const std::function<void(Job&)>& mutate) override;

 private:
  struct Lease {
    std::string node;
    std::int64_t until_ms = 0;
  };
  Result<void> write_job(const Job& job, bool insert);
  Result<void> write_transition(const Transition& t);

  sqlite3* db_ = nullptr;
  // Lock order: write_mutex_ before cache_mutex_; callers may hold their own locks (the job
  // manager's) but the store never calls out while holding these.
  mutable std::mutex write_mutex_;         // one writer at a time (SQLite connection); leases_
  mutable std::shared_mutex cache_mutex_;  // readers of jobs_
  std::map<std::int64_t, Job> jobs_;
  // Generation leases: in memory, as a restart requeues every generating job anyway.
  std::map<std::int64_t, Lease> leases_;
};

}  // namespace

Result<std::unique_ptr<JobStore>> JobStore::open(const std::filesystem::path& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return fail(ErrorCode::io_error, "cannot open job store: " + msg, db_path.string());
  }
  auto store = std::make_unique<SqliteJobStore>(db);
  sqlite3_busy_timeout(db, 5000);
  // WAL: readers never block the writer; synchronous=FULL: a committed transition survives
  // even an OS crash, not only a process kill.
  for (const char* pragma : {"PRAGMA journal_mode=WAL;", "PRAGMA synchronous=FULL;"})
    if (auto r = store->exec(pragma); !r) return std::unexpected(r.error());
  if (auto r = store->exec(schema); !r) return std::unexpected(r.error());
  if (auto r = store->load_all(); !r) return std::unexpected(r.error());
  return std::unique_ptr<JobStore>(std::move(store));
}

Result<void> SqliteJobStore::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown";
    sqlite3_free(err);
    return fail(ErrorCode::io_error, "job store: " + msg);
  }
  return {};
}

Result<void> SqliteJobStore::load_all() {
  Statement s(db_, (std::string("SELECT ") + job_row::columns + " FROM jobs").c_str());
  if (!s.ok()) return db_error(db_, "load jobs");
  std::unique_lock lock(cache_mutex_);
  while (s.step() == SQLITE_ROW) {
    Job j = read_job(s);
    jobs_[j.id] = std::move(j);
  }
  return {};
}

Result<void> SqliteJobStore::write_job(const Job& j, bool insert) {
  std::string sql = std::string(insert ? "INSERT" : "REPLACE") + " INTO jobs(" + job_row::columns +
                    ") VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
  Statement s(db_, sql.c_str());
  if (!s.ok()) return db_error(db_, "prepare job write");
  if (insert)
    s.bind_null(1);
  else
    s.bind(1, j.id);
  int column = 2;
  for (const auto& v : job_row::values(j)) s.bind(column++, v);
  if (s.step() != SQLITE_DONE) return db_error(db_, "write job");
  return {};
}

Result<void> SqliteJobStore::write_transition(const Transition& t) {
  Statement s(
      db_,
      "INSERT INTO transitions(job_id, from_state, to_state, at_ms, reason) VALUES(?,?,?,?,?)");
  s.bind(1, t.job_id);
  s.bind(2, t.from);
  s.bind(3, t.to);
  s.bind(4, t.at_ms);
  s.bind(5, t.reason);
  if (s.step() != SQLITE_DONE) return db_error(db_, "write transition");
  return {};
}

Result<Job> SqliteJobStore::create(Job job, const std::string& reason) {
  std::lock_guard lock(write_mutex_);
  job.created_ms = job.updated_ms = unix_ms_now();
  if (auto r = exec("BEGIN IMMEDIATE"); !r) return std::unexpected(r.error());
  auto r = write_job(job, true);
  if (r) {
    job.id = sqlite3_last_insert_rowid(db_);
    r = write_transition({job.id, "", std::string(to_string(job.state)), job.created_ms, reason});
  }
  if (!r || !exec("COMMIT")) {
    (void)exec("ROLLBACK");
    return std::unexpected(r ? Error{ErrorCode::io_error, "job store: commit failed"} : r.error());
  }
  std::unique_lock cache(cache_mutex_);
  jobs_[job.id] = job;
  return job;
}

std::optional<Job> SqliteJobStore::get(std::int64_t id) const {
  std::shared_lock lock(cache_mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

std::vector<Job> SqliteJobStore::list(const JobQuery& q) const {
  std::vector<Job> out;
  std::shared_lock lock(cache_mutex_);
  int skipped = 0;
  for (auto it = jobs_.rbegin(); it != jobs_.rend() && static_cast<int>(out.size()) < q.limit;
       ++it) {
    const Job& j = it->second;
    if (q.state && j.state != *q.state) continue;
    if (!q.machine.empty() && j.machine != q.machine) continue;
    if (skipped++ < q.offset) continue;
    out.push_back(j);
  }
  return out;
}

Result<Job> SqliteJobStore::commit_change(std::int64_t id, std::optional<JobState> to,
                                          const std::string& reason, const Refusal& refusal,
                                          const std::function<void(Job&)>& mutate) {
  std::lock_guard lock(write_mutex_);
  auto current = get(id);
  if (!current) return fail(ErrorCode::not_found, "no job " + std::to_string(id));
  Job job = *current;
  if (refusal)
    if (std::string why = refusal(job); !why.empty()) return fail(ErrorCode::conflict, why);
  if (mutate) mutate(job);
  apply_change(job, to);
  if (auto r = exec("BEGIN IMMEDIATE"); !r) return std::unexpected(r.error());
  auto r = write_job(job, false);
  if (r && to)
    r = write_transition({id, std::string(to_string(current->state)), std::string(to_string(*to)),
                          job.updated_ms, reason});
  if (r) r = exec("COMMIT");
  if (!r) {
    (void)exec("ROLLBACK");
    return std::unexpected(r.error());
  }
  if (to && *to != JobState::generating)
    leases_.erase(id);  // a lease lives as long as its generation
  std::unique_lock cache(cache_mutex_);
  jobs_[id] = job;
  return job;
}

Result<Job> SqliteJobStore::remove(std::int64_t id, const Refusal& refusal) {
  std::lock_guard lock(write_mutex_);
  auto current = get(id);
  if (!current) return fail(ErrorCode::not_found, "no job " + std::to_string(id));
  if (refusal)
    if (std::string why = refusal(*current); !why.empty()) return fail(ErrorCode::conflict, why);
  if (auto r = exec("BEGIN IMMEDIATE"); !r) return std::unexpected(r.error());
  Result<void> r;
  for (const char* sql :
       {"DELETE FROM jobs WHERE id = ?", "DELETE FROM transitions WHERE job_id = ?"}) {
    Statement s(db_, sql);
    s.bind(1, id);
    if (s.step() != SQLITE_DONE) {
      r = db_error(db_, "delete job");
      break;
    }
  }
  if (r) r = exec("COMMIT");
  if (!r) {
    (void)exec("ROLLBACK");
    return std::unexpected(r.error());
  }
  std::unique_lock cache(cache_mutex_);
  jobs_.erase(id);
  return *current;
}

std::vector<Transition> SqliteJobStore::transitions(std::int64_t id) const {
  std::lock_guard lock(write_mutex_);
  std::vector<Transition> out;
  Statement s(db_,
              "SELECT job_id, from_state, to_state, at_ms, reason FROM transitions WHERE job_id = "
              "? ORDER BY seq");
  s.bind(1, id);
  while (s.step() == SQLITE_ROW)
    out.push_back({s.int64(0), s.text(1), s.text(2), s.int64(3), s.text(4)});
  return out;
}

std::map<JobState, int> SqliteJobStore::count_by_state() const {
  std::map<JobState, int> out;
  for (int i = 0; i < job_state_count; ++i) out[static_cast<JobState>(i)] = 0;
  std::shared_lock lock(cache_mutex_);
  for (const auto& [id, j] : jobs_) ++out[j.state];
  return out;
}

int SqliteJobStore::count_live() const {
  std::shared_lock lock(cache_mutex_);
  int n = 0;
  for (const auto& [id, j] : jobs_)
    if (!is_terminal(j.state) && !(j.dry_run && j.state == JobState::ready)) ++n;
  return n;
}

Result<std::vector<Recovered>> SqliteJobStore::recover() {
  std::vector<Recovered> out;
  for (const Job& j : list({.limit = 1 << 30})) {
    auto r = recover_one(j);
    if (!r) return std::unexpected(r.error());
    if (const auto found = *r) out.push_back(*found);
  }
  return out;
}

Result<void> SqliteJobStore::add_upload(const Upload& u) {
  std::lock_guard lock(write_mutex_);
  Statement s(db_, "INSERT INTO uploads(id, path, kind, extension, bytes) VALUES(?,?,?,?,?)");
  s.bind(1, u.id);
  s.bind(2, u.path);
  s.bind(3, std::string(to_string(u.kind)));
  s.bind(4, u.extension);
  s.bind(5, u.bytes);
  if (s.step() != SQLITE_DONE) return db_error(db_, "write upload");
  return {};
}

std::optional<Upload> SqliteJobStore::find_upload(const std::string& id) const {
  std::lock_guard lock(write_mutex_);
  Statement s(db_, "SELECT id, path, kind, extension, bytes FROM uploads WHERE id = ?");
  s.bind(1, id);
  if (s.step() != SQLITE_ROW) return std::nullopt;
  return Upload{s.text(0), s.text(1), input_kind_from(s.text(2)).value_or(InputKind::image),
                s.text(3), s.int64(4)};
}

// Generation leases. The refusals run under write_mutex_, which also guards leases_.
Result<std::optional<Job>> SqliteJobStore::claim_generation(const std::string& node,
                                                            std::int64_t lease_ms) {
  for (;;) {
    std::optional<std::int64_t> oldest;
    {
      std::shared_lock lock(cache_mutex_);
      for (const auto& [id, j] : jobs_)
        if (j.state == JobState::queued) {
          oldest = id;
          break;
        }
    }
    if (!oldest) return std::optional<Job>{};
    auto claimed = commit_change(
        *oldest, JobState::generating, "claimed by node " + node,
        [&](const Job& j) {
          if (j.state != JobState::queued) return std::string("taken");
          leases_[j.id] = {node, unix_ms_now() + lease_ms};
          return std::string();
        },
        [](Job& j) {
          j.error.reset();
          j.warnings.clear();
          j.stage_timings.clear();
        });
    if (claimed) return std::optional<Job>{*claimed};
    if (claimed.error().code != ErrorCode::conflict && claimed.error().code != ErrorCode::not_found)
      return std::unexpected(claimed.error());
  }  // another worker took that one meanwhile: look again
}

namespace {

std::string lease_refusal(const Job& j, bool held) {
  if (j.state != JobState::generating || !held)
    return "lease lost: job " + std::to_string(j.id) +
           " is no longer generating under this node's lease";
  return {};
}

}  // namespace

Result<void> SqliteJobStore::renew_lease(std::int64_t id, const std::string& node,
                                         std::int64_t lease_ms) {
  auto r = commit_change(id, std::nullopt, "",
                         [&](const Job& j) {
                           auto it = leases_.find(id);
                           const bool held = it != leases_.end() && it->second.node == node &&
                                             it->second.until_ms > unix_ms_now();
                           if (held) it->second.until_ms = unix_ms_now() + lease_ms;
                           return lease_refusal(j, held);
                         },
                         {});
  if (!r) return std::unexpected(r.error());
  return {};
}

Result<Job> SqliteJobStore::finish_generation(std::int64_t id, const std::string& node, JobState to,
                                              const std::string& reason,
                                              const std::function<void(Job&)>& mutate) {
  return commit_change(
      id, to, reason,
      [&](const Job& j) {
        auto it = leases_.find(id);
        const bool held =
            it != leases_.end() && it->second.node == node && it->second.until_ms > unix_ms_now();
        if (std::string why = lease_refusal(j, held); !why.empty()) return why;
        return transition_refusal(j, to);
      },
      mutate);
}

Result<int> SqliteJobStore::requeue_expired_leases() {
  std::vector<std::int64_t> expired;
  {
    std::lock_guard lock(write_mutex_);
    for (const auto& [id, lease] : leases_)
      if (lease.until_ms <= unix_ms_now()) expired.push_back(id);
  }
  int n = 0;
  for (std::int64_t id : expired) {
    auto r = commit_change(id, JobState::queued, "lease expired: back to the queue",
                           [&](const Job& j) {
                             auto it = leases_.find(id);
                             if (j.state != JobState::generating || it == leases_.end() ||
                                 it->second.until_ms > unix_ms_now())
                               return std::string("lease still held");
                             return std::string();
                           },
                           {});
    if (r) ++n;
  }
  return n;
}

}  // namespace basso::server
