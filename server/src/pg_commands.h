#pragma once
// Operator commands between nodes and dead-node detection on PostgreSQL (docs/scale-out.md), as
// free functions over the store's connection; PgJobStore (pg_job_store.cpp) calls them under its
// connection mutex. Private to server/src.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "basso/server/job_store.h"
#include "pg_connection.h"

namespace basso::server::pg_commands {

std::vector<MachineOwner> machine_owners(pg::Connection& db);
// INSERT + NOTIFY basso_commands '<node>' in one transaction.
Result<std::int64_t> send(pg::Connection& db, const Command& command);
// `node`'s pending commands (oldest first), marked running in the same statement.
std::vector<Command> take(pg::Connection& db, const std::string& node);
Result<void> finish(pg::Connection& db, std::int64_t id, const std::optional<Error>& error);
Result<bool> expire(pg::Connection& db, std::int64_t id);
std::optional<Command> get(pg::Connection& db, std::int64_t id);
// Streaming/paused jobs on machines of nodes other than `node` silent for `silent_ms`: (job id,
// the silent node).
Result<std::vector<std::pair<std::int64_t, std::string>>> jobs_of_dead_nodes(
    pg::Connection& db, const std::string& node, std::int64_t silent_ms);

}  // namespace basso::server::pg_commands
