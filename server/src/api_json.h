#pragma once
// JSON shapes of the HTTP API (docs/api.md): jobs, errors, events. Private to server/src.

#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "basso/server/job_events.h"
#include "basso/server/job_manager.h"

namespace basso::server {

// The job as GET /api/jobs/{id} returns it; `live` adds ETA and machine state while streaming.
nlohmann::json job_json(const Job& job, const std::optional<LiveStatus>& live = {});
// {"error": {"code", "message", "field"?, "line"?, "file"?}}
nlohmann::json error_json(const Error& error);
std::string job_event_json(const Job& job, const std::string& reason);
std::string progress_event_json(const Job& job, const LinkProgress& progress);
// The SSE event of a job manager event: its type ("job", "progress", "machine") and JSON data.
std::pair<std::string, std::string> sse_event(const JobEvent& event);
nlohmann::json machine_json(const MachineConfig& machine,
                            const std::optional<MachineStatus>& status,
                            std::optional<std::int64_t> current_job);

}  // namespace basso::server
