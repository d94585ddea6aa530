// The PostgreSQL backend of JobStore: its schema and one-job changes (pg_job_store.h).
#include "pg_job_store.h"

namespace basso::server {
namespace pg_store {
namespace {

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
-- Every node's SSE events, numbered (pg_event_log.h); seq is the SSE id.
CREATE TABLE IF NOT EXISTS events (
  seq BIGSERIAL PRIMARY KEY, type TEXT NOT NULL, data TEXT NOT NULL, at_ms BIGINT NOT NULL);
-- Operator actions for the node that owns the job's machine (pg_commands.cpp).
CREATE TABLE IF NOT EXISTS commands (
  id BIGSERIAL PRIMARY KEY, node TEXT NOT NULL, job_id BIGINT NOT NULL, action TEXT NOT NULL,
  from_node TEXT NOT NULL, state TEXT NOT NULL, error_code TEXT, error_message TEXT,
  created_ms BIGINT NOT NULL, done_ms BIGINT);
CREATE INDEX IF NOT EXISTS commands_pending ON commands(node, id) WHERE state = 'pending';
COMMIT;
)SQL";

}  // namespace

Result<void> PgJobStore::init() { return db_->script(schema); }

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
  // The SSE event of a state change (or of a start request) in the same transaction: events of
  // one job are numbered in the order of its changes, whichever nodes made them.
  const bool started = job.start_requested && !current.start_requested;
  if (to || started)
    if (auto e =
            pg_events::insert(*db_, "job", job_event_json(job, to ? reason : "start requested"));
        !e)
      return std::unexpected(e.error());
  return job;
}

}  // namespace pg_store

Result<std::unique_ptr<JobStore>> open_postgres(const std::string& url, const std::string& node) {
  auto c = pg::Connection::open(url);
  if (!c) return std::unexpected(c.error());
  auto store = std::make_unique<pg_store::PgJobStore>(std::move(*c), node);
  if (auto r = store->init(); !r) return std::unexpected(r.error());
  return std::unique_ptr<JobStore>(std::move(store));
}

}  // namespace basso::server
