// The PostgreSQL backend of JobStore (job_store.h, docs/scale-out.md): several bassod nodes
// share jobs, transitions, uploads, the machine registry and the nodes' heartbeats. Every read
// goes to the server (no cache: another node may have changed the row). Each change is one
// transaction that locks the job row (SELECT ... FOR UPDATE), so a refusal and its change are
// one step against every writer on every node. One connection per store, used under a mutex.
#include <mutex>

#include <nlohmann/json.hpp>

#include "basso/server/job_store.h"
#include "job_row.h"
#include "pg_connection.h"

namespace basso::server {
namespace {

using nlohmann::json;
using pg::Param;

// Created under an advisory lock, so nodes starting together do not race on CREATE.
constexpr const char* schema = R"SQL(
BEGIN;
SELECT pg_advisory_xact_lock(1717);
CREATE TABLE IF NOT EXISTS nodes (name TEXT PRIMARY KEY, heartbeat_ms BIGINT NOT NULL);
CREATE TABLE IF NOT EXISTS machines (
  name TEXT PRIMARY KEY, node TEXT NOT NULL REFERENCES nodes(name), updated_ms BIGINT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs (
  id BIGSERIAL PRIMARY KEY, name TEXT NOT NULL, machine TEXT NOT NULL,
  state TEXT NOT NULL, input_kind TEXT NOT NULL, input_file TEXT NOT NULL, spec_json TEXT NOT NULL,
  dry_run BIGINT NOT NULL, start_requested BIGINT NOT NULL,
  created_ms BIGINT NOT NULL, updated_ms BIGINT NOT NULL, started_ms BIGINT NOT NULL,
  finished_ms BIGINT NOT NULL, lines_total BIGINT NOT NULL, lines_sent BIGINT NOT NULL,
  lines_acked BIGINT NOT NULL, last_acked_line BIGINT NOT NULL, resume_from_line BIGINT NOT NULL,
  estimated_seconds DOUBLE PRECISION NOT NULL, stage_timings TEXT NOT NULL, warnings TEXT NOT NULL,
  error_code TEXT, error_message TEXT, error_field TEXT,
  lease_node TEXT, lease_until_ms BIGINT);
CREATE INDEX IF NOT EXISTS jobs_queued ON jobs(id) WHERE state = 'queued';
-- At most one active streaming job per machine, whichever node tries.
CREATE UNIQUE INDEX IF NOT EXISTS jobs_one_active_stream ON jobs(machine)
  WHERE state IN ('streaming', 'paused');
CREATE TABLE IF NOT EXISTS transitions (
  seq BIGSERIAL PRIMARY KEY, job_id BIGINT NOT NULL, from_state TEXT NOT NULL,
  to_state TEXT NOT NULL, at_ms BIGINT NOT NULL, reason TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS transitions_job ON transitions(job_id);
CREATE TABLE IF NOT EXISTS uploads (
  id TEXT PRIMARY KEY, path TEXT NOT NULL, kind TEXT NOT NULL, extension TEXT NOT NULL,
  bytes BIGINT NOT NULL);
COMMIT;
)SQL";

// Column c of row `row` of a result, as job_row::read reads a row.
struct PgRow {
  const pg::Rows& rows;
  int row;
  std::int64_t int64(int c) const { return rows.int64(row, c); }
  double real(int c) const { return rows.real(row, c); }
  std::string text(int c) const { return rows.text(row, c); }
  bool null(int c) const { return rows.null(row, c); }
};

Job read_job(const pg::Rows& rows, int row) { return job_row::read(PgRow{rows, row}); }

// $1..$23: every column but id, in job_row::columns order, as text parameters.
std::vector<Param> job_params(const Job& j) {
  std::vector<Param> p;
  for (const auto& v : job_row::values(j)) {
    if (const auto* t = std::get_if<std::string>(&v))
      p.emplace_back(*t);
    else if (const auto* i = std::get_if<std::int64_t>(&v))
      p.emplace_back(std::to_string(*i));
    else if (const auto* d = std::get_if<double>(&v))
      p.emplace_back(json(*d).dump());  // shortest text that reads back the same double
    else
      p.emplace_back(std::nullopt);
  }
  return p;
}

std::string numbered(int from, int count) {  // "$from, ..., $(from+count-1)"
  std::string s;
  for (int i = 0; i < count; ++i) s += (i ? ", $" : "$") + std::to_string(from + i);
  return s;
}

// What a change does to the lease columns.
struct LeaseChange {
  enum { keep, clear, take } what = keep;
  std::string node;
  std::int64_t ms = 0;
};

// The lease as the locked row has it.
struct LeaseRow {
  std::string node;
  bool live = false;  // not yet expired by the database's clock
};

using LeaseRefusal = std::function<std::string(const Job&, const LeaseRow&)>;

class PgJobStore final : public JobStore {
 public:
  PgJobStore(std::unique_ptr<pg::Connection> c, std::string node)
      : db_(std::move(c)), node_(std::move(node)) {}

  Result<void> init() { return db_->script(schema); }

  Result<Job> create(Job job, const std::string& reason) override {
    std::lock_guard lock(mutex_);
    job.created_ms = job.updated_ms = unix_ms_now();
    if (auto r = db_->exec("BEGIN"); !r) return std::unexpected(r.error());
    std::string cols = std::string(job_row::written_columns);  // without "id, "
    auto id = db_->exec("INSERT INTO jobs(" + cols + ") VALUES(" +
                            numbered(1, job_row::column_count - 1) + ") RETURNING id",
                        job_params(job));
    if (!id) return abort(id.error());
    job.id = id->int64(0, 0);
    if (auto t = write_transition(
            {job.id, "", std::string(to_string(job.state)), job.created_ms, reason});
        !t)
      return abort(t.error());
    if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
    return job;
  }

  std::optional<Job> get(std::int64_t id) const override {
    std::lock_guard lock(mutex_);
    auto r = db_->exec(std::string("SELECT ") + job_row::columns + " FROM jobs WHERE id = $1",
                       {std::to_string(id)});
    if (!r || r->size() == 0) return std::nullopt;
    return read_job(*r, 0);
  }

  std::vector<Job> list(const JobQuery& q) const override {
    std::lock_guard lock(mutex_);
    auto r = db_->exec(
        std::string("SELECT ") + job_row::columns +
            " FROM jobs WHERE ($1::text IS NULL OR state = $1) AND ($2 = '' OR machine = $2)"
            " ORDER BY id DESC LIMIT $3 OFFSET $4",
        {q.state ? Param(std::string(to_string(*q.state))) : std::nullopt, q.machine,
         std::to_string(q.limit), std::to_string(q.offset)});
    std::vector<Job> out;
    if (r)
      for (int i = 0; i < r->size(); ++i) out.push_back(read_job(*r, i));
    return out;
  }

  Result<Job> remove(std::int64_t id, const Refusal& refusal) override {
    std::lock_guard lock(mutex_);
    if (auto r = db_->exec("BEGIN"); !r) return std::unexpected(r.error());
    auto current = lock_row(id);
    if (!current) return abort(current.error());
    if (refusal)
      if (std::string why = refusal(current->first); !why.empty())
        return abort({ErrorCode::conflict, why});
    for (const char* sql :
         {"DELETE FROM jobs WHERE id = $1", "DELETE FROM transitions WHERE job_id = $1"})
      if (auto d = db_->exec(sql, {std::to_string(id)}); !d) return abort(d.error());
    if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
    return current->first;
  }

  std::vector<Transition> transitions(std::int64_t id) const override {
    std::lock_guard lock(mutex_);
    std::vector<Transition> out;
    auto r = db_->exec(
        "SELECT job_id, from_state, to_state, at_ms, reason FROM transitions WHERE job_id = $1 "
        "ORDER BY seq",
        {std::to_string(id)});
    if (r)
      for (int i = 0; i < r->size(); ++i)
        out.push_back(
            {r->int64(i, 0), r->text(i, 1), r->text(i, 2), r->int64(i, 3), r->text(i, 4)});
    return out;
  }

  std::map<JobState, int> count_by_state() const override {
    std::lock_guard lock(mutex_);
    std::map<JobState, int> out;
    for (int i = 0; i < job_state_count; ++i) out[static_cast<JobState>(i)] = 0;
    if (auto r = db_->exec("SELECT state, count(*) FROM jobs GROUP BY state"))
      for (int i = 0; i < r->size(); ++i)
        if (auto s = job_state_from(r->text(i, 0))) out[*s] = static_cast<int>(r->int64(i, 1));
    return out;
  }

  int count_live() const override {
    std::lock_guard lock(mutex_);
    auto r = db_->exec(
        "SELECT count(*) FROM jobs WHERE state NOT IN ('done', 'failed', 'cancelled', "
        "'interrupted') "
        "AND NOT (dry_run = 1 AND state = 'ready')");
    return r ? static_cast<int>(r->int64(0, 0)) : 0;
  }

  Result<std::vector<Recovered>> recover() override;

  Result<void> add_upload(const Upload& u) override {
    std::lock_guard lock(mutex_);
    auto r = db_->exec(
        "INSERT INTO uploads(id, path, kind, extension, bytes) VALUES($1, $2, $3, $4, $5)",
        {u.id, u.path, std::string(to_string(u.kind)), u.extension, std::to_string(u.bytes)});
    if (!r) return std::unexpected(r.error());
    return {};
  }

  std::optional<Upload> find_upload(const std::string& id) const override {
    std::lock_guard lock(mutex_);
    auto r = db_->exec("SELECT id, path, kind, extension, bytes FROM uploads WHERE id = $1", {id});
    if (!r || r->size() == 0) return std::nullopt;
    return Upload{r->text(0, 0), r->text(0, 1),
                  input_kind_from(r->text(0, 2)).value_or(InputKind::image), r->text(0, 3),
                  r->int64(0, 4)};
  }

  bool shared() const override { return true; }
  Result<void> join(const std::vector<std::string>& machines) override;
  Result<void> heartbeat() override;
  Result<std::optional<Job>> claim_generation(const std::string& node,
                                              std::int64_t lease_ms) override;
  Result<void> renew_lease(std::int64_t id, const std::string& node,
                           std::int64_t lease_ms) override;
  Result<Job> finish_generation(std::int64_t id, const std::string& node, JobState to,
                                const std::string& reason,
                                const std::function<void(Job&)>& mutate) override;
  Result<int> requeue_expired_leases() override;

 protected:
  Result<Job> commit_change(std::int64_t id, std::optional<JobState> to, const std::string& reason,
                            const Refusal& refusal,
                            const std::function<void(Job&)>& mutate) override {
    std::lock_guard lock(mutex_);
    if (auto r = db_->exec("BEGIN"); !r) return std::unexpected(r.error());
    LeaseRefusal lr;
    if (refusal) lr = [&](const Job& j, const LeaseRow&) { return refusal(j); };
    auto job =
        locked_change(id, to, reason, lr, mutate,
                      {to && *to != JobState::generating ? LeaseChange::clear : LeaseChange::keep});
    if (!job) return abort(job.error());
    if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
    return job;
  }

 private:
  std::unexpected<Error> abort(Error e) const {
    db_->rollback();
    return std::unexpected(std::move(e));
  }
  Result<void> write_transition(const Transition& t) const {
    auto r = db_->exec(
        "INSERT INTO transitions(job_id, from_state, to_state, at_ms, reason) VALUES($1, $2, $3, "
        "$4, $5)",
        {std::to_string(t.job_id), t.from, t.to, std::to_string(t.at_ms), t.reason});
    if (!r) return std::unexpected(r.error());
    return {};
  }
  // Inside a transaction: the row, locked until COMMIT, and its lease.
  Result<std::pair<Job, LeaseRow>> lock_row(std::int64_t id) const {
    auto r =
        db_->exec(std::string("SELECT ") + job_row::columns + ", lease_node, lease_until_ms > " +
                      pg::now_ms + " FROM jobs WHERE id = $1 FOR UPDATE",
                  {std::to_string(id)});
    if (!r) return std::unexpected(r.error());
    if (r->size() == 0) return fail(ErrorCode::not_found, "no job " + std::to_string(id));
    return std::pair{read_job(*r, 0), LeaseRow{r->text(0, 24), r->text(0, 25) == "t"}};
  }
  // Inside a transaction: refusal, mutate, UPDATE and the transition row.
  Result<Job> locked_change(std::int64_t id, std::optional<JobState> to, const std::string& reason,
                            const LeaseRefusal& refusal, const std::function<void(Job&)>& mutate,
                            const LeaseChange& lease);

  std::unique_ptr<pg::Connection> db_;
  std::string node_;
  mutable std::mutex mutex_;  // one statement sequence at a time on the connection
};

Result<Job> PgJobStore::locked_change(std::int64_t id, std::optional<JobState> to,
                                      const std::string& reason, const LeaseRefusal& refusal,
                                      const std::function<void(Job&)>& mutate,
                                      const LeaseChange& lease) {
  auto row = lock_row(id);
  if (!row) return std::unexpected(row.error());
  auto& [current, held] = *row;
  if (refusal)
    if (std::string why = refusal(current, held); !why.empty())
      return fail(ErrorCode::conflict, why);
  Job job = current;
  if (mutate) mutate(job);
  apply_change(job, to);
  auto params = job_params(job);
  params.emplace_back(std::to_string(id));
  std::string sql = "UPDATE jobs SET (" + std::string(job_row::written_columns) + ") = (" +
                    numbered(1, job_row::column_count - 1) + ")";
  if (lease.what == LeaseChange::clear) sql += ", lease_node = NULL, lease_until_ms = NULL";
  if (lease.what == LeaseChange::take) {
    sql += ", lease_node = $25, lease_until_ms = " + std::string(pg::now_ms) + " + $26";
    params.insert(params.end(), {lease.node, std::to_string(lease.ms)});
  }
  sql += " WHERE id = $24";
  if (auto u = db_->exec(sql, params); !u) {
    if (u.error().code == ErrorCode::conflict)  // the one-active-stream index
      return fail(ErrorCode::conflict, "machine '" + job.machine + "' already streams another job");
    return std::unexpected(u.error());
  }
  if (to)
    if (auto t = write_transition({id, std::string(to_string(current.state)),
                                   std::string(to_string(*to)), job.updated_ms, reason});
        !t)
      return std::unexpected(t.error());
  return job;
}

// --- several nodes: registry, heartbeats, generation leases ---

Result<void> PgJobStore::heartbeat() {
  std::lock_guard lock(mutex_);
  auto r = db_->exec(std::string("INSERT INTO nodes(name, heartbeat_ms) VALUES($1, ") + pg::now_ms +
                         ") ON CONFLICT (name) DO UPDATE SET heartbeat_ms = excluded.heartbeat_ms",
                     {node_});
  if (!r) return std::unexpected(r.error());
  return {};
}

Result<void> PgJobStore::join(const std::vector<std::string>& machines) {
  if (auto h = heartbeat(); !h) return h;
  std::lock_guard lock(mutex_);
  for (const auto& m : machines) {
    // Only the node with the port streams to a machine: the latest node to configure it owns it.
    auto r = db_->exec(std::string("INSERT INTO machines(name, node, updated_ms) VALUES($1, $2, ") +
                           pg::now_ms +
                           ") ON CONFLICT (name) DO UPDATE SET node = excluded.node, updated_ms = "
                           "excluded.updated_ms",
                       {m, node_});
    if (!r) return std::unexpected(r.error());
  }
  return {};
}

Result<std::optional<Job>> PgJobStore::claim_generation(const std::string& node,
                                                        std::int64_t lease_ms) {
  std::lock_guard lock(mutex_);
  if (auto r = db_->exec("BEGIN"); !r) return std::unexpected(r.error());
  // Rows another node is claiming right now are skipped, not waited for.
  auto next = db_->exec(
      "SELECT id FROM jobs WHERE state = 'queued' ORDER BY id LIMIT 1 FOR UPDATE SKIP LOCKED");
  if (!next) return abort(next.error());
  if (next->size() == 0) {
    db_->rollback();
    return std::optional<Job>{};
  }
  auto job = locked_change(next->int64(0, 0), JobState::generating, "claimed by node " + node, {},
                           [](Job& j) {
                             j.error.reset();
                             j.warnings.clear();
                             j.stage_timings.clear();
                           },
                           {LeaseChange::take, node, lease_ms});
  if (!job) return abort(job.error());
  if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
  return std::optional<Job>{*job};
}

namespace {

std::string lease_refusal(const Job& j, const LeaseRow& lease, const std::string& node) {
  if (j.state != JobState::generating || lease.node != node || !lease.live)
    return "lease lost: job " + std::to_string(j.id) + " is no longer generating under node " +
           node + "'s lease";
  return {};
}

}  // namespace

Result<void> PgJobStore::renew_lease(std::int64_t id, const std::string& node,
                                     std::int64_t lease_ms) {
  std::lock_guard lock(mutex_);
  auto r = db_->exec(
      std::string("UPDATE jobs SET lease_until_ms = ") + pg::now_ms +
          " + $3 WHERE id = $1 AND state = 'generating' AND lease_node = $2 AND lease_until_ms > " +
          pg::now_ms,
      {std::to_string(id), node, std::to_string(lease_ms)});
  if (!r) return std::unexpected(r.error());
  if (r->affected() == 0) return fail(ErrorCode::conflict, "lease lost: job " + std::to_string(id));
  return {};
}

Result<Job> PgJobStore::finish_generation(std::int64_t id, const std::string& node, JobState to,
                                          const std::string& reason,
                                          const std::function<void(Job&)>& mutate) {
  std::lock_guard lock(mutex_);
  if (auto r = db_->exec("BEGIN"); !r) return std::unexpected(r.error());
  auto job = locked_change(id, to, reason,
                           [&](const Job& j, const LeaseRow& lease) {
                             if (std::string why = lease_refusal(j, lease, node); !why.empty())
                               return why;
                             return transition_refusal(j, to);
                           },
                           mutate, {LeaseChange::clear});
  if (!job) return abort(job.error());
  if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
  return job;
}

Result<int> PgJobStore::requeue_expired_leases() {
  std::lock_guard lock(mutex_);
  const std::string now = pg::now_ms;
  auto r = db_->exec(
      "WITH r AS (UPDATE jobs SET state = 'queued', lease_node = NULL, lease_until_ms = NULL, "
      "updated_ms = " +
      now + " WHERE state = 'generating' AND lease_until_ms <= " + now +
      " RETURNING id, updated_ms) INSERT INTO transitions(job_id, from_state, to_state, at_ms, "
      "reason) "
      "SELECT id, 'generating', 'queued', updated_ms, 'lease expired: back to the queue' FROM r");
  if (!r) return std::unexpected(r.error());
  return static_cast<int>(r->affected());
}

Result<std::vector<Recovered>> PgJobStore::recover() {
  std::vector<std::int64_t> ids;
  {
    std::lock_guard lock(mutex_);
    // This node's own leases died with its last run; its machines' streams were cut.
    auto r = db_->exec(
        "SELECT id FROM jobs WHERE (state = 'generating' AND lease_node = $1) OR "
        "(state IN ('streaming', 'paused') AND machine IN (SELECT name FROM machines WHERE node = "
        "$1)) "
        "ORDER BY id",
        {node_});
    if (!r) return std::unexpected(r.error());
    for (int i = 0; i < r->size(); ++i) ids.push_back(r->int64(i, 0));
  }
  std::vector<Recovered> out;
  for (std::int64_t id : ids) {
    auto job = get(id);
    if (!job) continue;
    auto rec = recover_one(*job);
    if (!rec) return std::unexpected(rec.error());
    if (const auto found = *rec) out.push_back(*found);
  }
  if (auto n = requeue_expired_leases(); !n) return std::unexpected(n.error());
  return out;
}

}  // namespace

Result<std::unique_ptr<JobStore>> open_postgres(const std::string& url, const std::string& node) {
  auto c = pg::Connection::open(url);
  if (!c) return std::unexpected(c.error());
  auto store = std::make_unique<PgJobStore>(std::move(*c), node);
  if (auto r = store->init(); !r) return std::unexpected(r.error());
  return std::unique_ptr<JobStore>(std::move(store));
}

}  // namespace basso::server
