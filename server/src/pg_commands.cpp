// Operator commands between nodes on PostgreSQL (pg_commands.h).
#include "pg_commands.h"

#include <algorithm>

#include "job_row.h"

namespace basso::server::pg_commands {

namespace {

constexpr const char* command_columns =
    "id, node, job_id, action, from_node, state, error_code, error_message";

Command read_command(const pg::Rows& r, int i) {
  Command c{r.int64(i, 0), r.text(i, 1), r.int64(i, 2), r.text(i, 3),
            r.text(i, 4),  r.text(i, 5), std::nullopt};
  Job as_job;  // the error columns read as a job's
  job_row::read_error(as_job, !r.null(i, 6), r.text(i, 6), r.text(i, 7), "");
  c.error = as_job.error;
  return c;
}

}  // namespace

std::vector<MachineOwner> machine_owners(pg::Connection& db) {
  std::vector<MachineOwner> out;
  auto r = db.exec(
      "SELECT m.name, m.node, coalesce(n.heartbeat_ms, 0) FROM machines m LEFT JOIN nodes n ON "
      "n.name = m.node ORDER BY m.name");
  if (r)
    for (int i = 0; i < r->size(); ++i)
      out.push_back({r->text(i, 0), r->text(i, 1), r->int64(i, 2)});
  return out;
}

Result<std::int64_t> send(pg::Connection& db, const Command& c) {
  if (auto b = db.exec("BEGIN"); !b) return std::unexpected(b.error());
  auto id = db.exec(std::string("INSERT INTO commands(node, job_id, action, from_node, state, "
                                "created_ms) VALUES($1, $2, $3, $4, 'pending', ") +
                        pg::now_ms + ") RETURNING id",
                    {c.node, std::to_string(c.job_id), c.action, c.from_node});
  if (!id) {
    db.rollback();
    return std::unexpected(id.error());
  }
  if (auto n = db.exec("SELECT pg_notify('basso_commands', $1)", {c.node}); !n) {
    db.rollback();
    return std::unexpected(n.error());
  }
  if (auto k = db.exec("COMMIT"); !k) {
    db.rollback();
    return std::unexpected(k.error());
  }
  return id->int64(0, 0);
}

std::vector<Command> take(pg::Connection& db, const std::string& node) {
  auto r = db.exec(std::string("UPDATE commands SET state = 'running' WHERE id IN (SELECT id FROM "
                               "commands WHERE node = $1 AND state = 'pending' ORDER BY id FOR "
                               "UPDATE SKIP LOCKED) RETURNING ") +
                       command_columns,
                   {node});
  std::vector<Command> out;
  if (r)
    for (int i = 0; i < r->size(); ++i) out.push_back(read_command(*r, i));
  std::sort(out.begin(), out.end(), [](const Command& a, const Command& b) { return a.id < b.id; });
  return out;
}

Result<void> finish(pg::Connection& db, std::int64_t id, const std::optional<Error>& error) {
  auto r = db.exec(std::string("UPDATE commands SET state = $2, error_code = $3, error_message = "
                               "$4, done_ms = ") +
                       pg::now_ms + " WHERE id = $1",
                   {std::to_string(id), error ? "failed" : "done",
                    error ? pg::Param(std::string(to_string(error->code))) : std::nullopt,
                    error ? pg::Param(error->message) : std::nullopt});
  if (!r) return std::unexpected(r.error());
  return {};
}

Result<bool> expire(pg::Connection& db, std::int64_t id) {
  auto r = db.exec("UPDATE commands SET state = 'expired' WHERE id = $1 AND state = 'pending'",
                   {std::to_string(id)});
  if (!r) return std::unexpected(r.error());
  return r->affected() == 1;
}

std::optional<Command> get(pg::Connection& db, std::int64_t id) {
  auto r = db.exec(std::string("SELECT ") + command_columns + " FROM commands WHERE id = $1",
                   {std::to_string(id)});
  if (!r || r->size() == 0) return std::nullopt;
  return read_command(*r, 0);
}

Result<std::vector<std::pair<std::int64_t, std::string>>> jobs_of_dead_nodes(
    pg::Connection& db, const std::string& node, std::int64_t silent_ms) {
  auto r = db.exec(std::string("SELECT j.id, m.node FROM jobs j JOIN machines m ON m.name = "
                               "j.machine JOIN nodes n ON n.name = "
                               "m.node WHERE j.state IN ('streaming', 'paused') AND m.node <> $1 "
                               "AND n.heartbeat_ms < ") +
                       pg::now_ms + " - $2 ORDER BY j.id",
                   {node, std::to_string(silent_ms)});
  if (!r) return std::unexpected(r.error());
  std::vector<std::pair<std::int64_t, std::string>> out;
  out.reserve(static_cast<std::size_t>(r->size()));
  for (int i = 0; i < r->size(); ++i) out.emplace_back(r->int64(i, 0), r->text(i, 1));
  return out;
}

}  // namespace basso::server::pg_commands
