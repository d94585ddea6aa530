#pragma once
// The PostgreSQL backend of JobStore (job_store.h, docs/scale-out.md): several bassod nodes
// share jobs, transitions, uploads, the machine registry and the nodes' heartbeats. Every read
// goes to the server (no cache: another node may have changed the row). Each change is one
// transaction that locks the job row (SELECT ... FOR UPDATE), so a refusal and its change are
// one step against every writer on every node. One connection per store, used under a mutex.
// pg_job_store.cpp: schema, one-job changes; pg_job_store_nodes.cpp: heartbeats, generation
// leases, recovery, dead nodes. Private to server/src.

#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api_json.h"
#include "basso/server/job_store.h"
#include "job_row.h"
#include "pg_commands.h"
#include "pg_connection.h"
#include "pg_events.h"

namespace basso::server::pg_store {

using nlohmann::json;
using pg::Param;

// Column c of row `row` of a result, as job_row::read reads a row.
struct PgRow {
  const pg::Rows& rows;
  int row;
  std::int64_t int64(int c) const { return rows.int64(row, c); }
  double real(int c) const { return rows.real(row, c); }
  std::string text(int c) const { return rows.text(row, c); }
  bool null(int c) const { return rows.null(row, c); }
};

inline Job read_job(const pg::Rows& rows, int row) { return job_row::read(PgRow{rows, row}); }

// $1..$23: every column but id, in job_row::columns order, as text parameters.
inline std::vector<Param> job_params(const Job& j) {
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

inline std::string numbered(int from, int count) {  // "$from, ..., $(from+count-1)"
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

  Result<void> init();  // the schema, if absent (pg_job_store.cpp)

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
    if (auto e = pg_events::insert(*db_, "job", job_event_json(job, reason)); !e)
      return abort(e.error());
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
    if (auto e = pg_events::insert(*db_, "job", json{{"id", id}, {"state", "deleted"}}.dump()); !e)
      return abort(e.error());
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
  Result<std::vector<Job>> interrupt_dead_nodes(std::int64_t silent_ms) override;

  std::vector<MachineOwner> machine_owners() const override {
    std::lock_guard lock(mutex_);
    return pg_commands::machine_owners(*db_);
  }
  Result<std::int64_t> send_command(const Command& c) override {
    std::lock_guard lock(mutex_);
    return pg_commands::send(*db_, c);
  }
  std::vector<Command> take_commands() override {
    std::lock_guard lock(mutex_);
    return pg_commands::take(*db_, node_);
  }
  Result<void> finish_command(std::int64_t id, const std::optional<Error>& error) override {
    std::lock_guard lock(mutex_);
    return pg_commands::finish(*db_, id, error);
  }
  Result<bool> expire_command(std::int64_t id) override {
    std::lock_guard lock(mutex_);
    return pg_commands::expire(*db_, id);
  }
  std::optional<Command> command(std::int64_t id) const override {
    std::lock_guard lock(mutex_);
    return pg_commands::get(*db_, id);
  }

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

}  // namespace basso::server::pg_store
