// The PostgreSQL backend of JobStore across nodes (pg_job_store.h): the machine registry,
// heartbeats, generation leases, recovery of this node's work and the streams of dead nodes.
#include "pg_job_store.h"

namespace basso::server::pg_store {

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
  if (auto b = db_->exec("BEGIN"); !b) return std::unexpected(b.error());
  auto r = db_->exec(
      "WITH r AS (UPDATE jobs SET state = 'queued', lease_node = NULL, lease_until_ms = NULL, "
      "updated_ms = " +
      now + " WHERE state = 'generating' AND lease_until_ms <= " + now + " RETURNING " +
      job_row::columns +
      "), t AS (INSERT INTO transitions(job_id, from_state, to_state, at_ms, reason) "
      "SELECT id, 'generating', 'queued', updated_ms, 'lease expired: back to the queue' FROM r) "
      "SELECT * FROM r ORDER BY id");
  if (!r) return abort(r.error());
  for (int i = 0; i < r->size(); ++i)  // their events, after the row locks (pg_events.h)
    if (auto e = pg_events::insert(
            *db_, "job", job_event_json(read_job(*r, i), "lease expired: back to the queue"));
        !e)
      return abort(e.error());
  if (auto c = db_->exec("COMMIT"); !c) return abort(c.error());
  return r->size();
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
    if (const auto recovered = *rec) out.push_back(*recovered);
  }
  if (auto n = requeue_expired_leases(); !n) return std::unexpected(n.error());
  return out;
}

Result<std::vector<Job>> PgJobStore::interrupt_dead_nodes(std::int64_t silent_ms) {
  std::vector<std::pair<std::int64_t, std::string>> found;
  {
    std::lock_guard lock(mutex_);
    auto f = pg_commands::jobs_of_dead_nodes(*db_, node_, silent_ms);
    if (!f) return std::unexpected(f.error());
    found = std::move(*f);
  }
  std::vector<Job> out;
  for (const auto& [id, node] : found) {  // check-and-set: a job that moved on meanwhile stays
    const std::string reason = "node " + node + " went silent (no heartbeat for " +
                               std::to_string(silent_ms) +
                               " ms) while streaming; machine position may be lost";
    auto t = transition_from(id, {JobState::streaming, JobState::paused}, JobState::interrupted,
                             reason, [&](Job& j) {
                               j.error = Error{ErrorCode::connection_lost, reason};
                             });
    if (t) out.push_back(*t);
  }
  return out;
}

}  // namespace basso::server::pg_store
