#include "api_json.h"

#include <chrono>
#include <ctime>

namespace basso::server {

using nlohmann::json;

namespace {

// RFC 3339 UTC with milliseconds; null for 0 (not yet).
json timestamp(std::int64_t unix_ms) {
  if (unix_ms <= 0) return nullptr;
  std::time_t secs = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(unix_ms % 1000));
  return out;
}

}  // namespace

json error_json(const Error& e) {
  json body{{"code", std::string(to_string(e.code))}, {"message", e.message}};
  if (!e.field.empty()) body["field"] = e.field;
  if (!e.file.empty()) body["file"] = e.file;
  if (e.line > 0) body["line"] = e.line;
  if (e.column > 0) body["column"] = e.column;
  return json{{"error", body}};
}

json job_json(const Job& j, const std::optional<LiveStatus>& live) {
  json timings = json::object();
  for (const auto& t : j.stage_timings) timings[t.stage] = t.seconds;
  json files = json::array();
  json out{
      {"id", j.id},
      {"name", j.name},
      {"machine", j.machine.empty() ? json(nullptr) : json(j.machine)},
      {"state", std::string(to_string(j.state))},
      {"input_kind", std::string(to_string(j.input_kind))},
      {"dry_run", j.dry_run},
      {"start_requested", j.start_requested},
      {"created_at", timestamp(j.created_ms)},
      {"updated_at", timestamp(j.updated_ms)},
      {"started_at", timestamp(j.started_ms)},
      {"finished_at", timestamp(j.finished_ms)},
      {"progress_percent", j.progress_percent()},
      {"lines_total", j.lines_total},
      {"lines_sent", j.lines_sent},
      {"lines_acked", j.lines_acked},
      {"last_acked_line", j.last_acked_line},
      {"resume_from_line", j.resume_from_line},
      {"estimated_seconds", j.estimated_seconds > 0 ? json(j.estimated_seconds) : json(nullptr)},
      {"eta_seconds", nullptr},
      {"stage_timings", timings},
      {"warnings", j.warnings},
      {"error", j.error ? error_json(*j.error)["error"] : json(nullptr)},
      {"links",
       {{"self", "/api/jobs/" + std::to_string(j.id)},
        {"files", "/api/jobs/" + std::to_string(j.id) + "/files/"}}},
  };
  if (live) {
    if (live->remaining_seconds) out["eta_seconds"] = *live->remaining_seconds;
    out["machine_state"] = live->machine_state;
  } else if (j.estimated_seconds > 0 &&
             (j.state == JobState::streaming || j.state == JobState::paused)) {
    out["eta_seconds"] = j.estimated_seconds * (1.0 - j.progress_percent() / 100.0);
  }
  return out;
}

std::string job_event_json(const Job& j, const std::string& reason) {
  return json{{"id", j.id},
              {"state", std::string(to_string(j.state))},
              {"machine", j.machine},
              {"reason", reason},
              {"lines_total", j.lines_total},
              {"lines_acked", j.lines_acked},
              {"error", j.error ? error_json(*j.error)["error"] : json(nullptr)}}
      .dump();
}

std::string progress_event_json(const Job& j, const LinkProgress& p) {
  return json{{"id", j.id},
              {"state", std::string(to_string(j.state))},
              {"lines_total", j.lines_total},
              {"lines_sent", j.lines_sent},
              {"lines_acked", j.lines_acked},
              {"last_acked_line", j.last_acked_line},
              {"progress_percent", j.progress_percent()},
              {"eta_seconds", p.remaining_seconds ? json(*p.remaining_seconds) : json(nullptr)},
              {"machine_state", p.machine_state}}
      .dump();
}

std::pair<std::string, std::string> sse_event(const JobEvent& event) {
  struct Render {
    std::pair<std::string, std::string> operator()(const JobChanged& e) const {
      return {"job", job_event_json(e.job, e.reason)};
    }
    std::pair<std::string, std::string> operator()(const JobDeleted& e) const {
      return {"job", json{{"id", e.id}, {"state", "deleted"}}.dump()};
    }
    std::pair<std::string, std::string> operator()(const JobProgress& e) const {
      return {"progress", progress_event_json(e.job, e.progress)};
    }
    std::pair<std::string, std::string> operator()(const MachineChanged& e) const {
      return {"machine", machine_json(*e.machine, e.status, e.current_job).dump()};
    }
  };
  return std::visit(Render{}, event);
}

json machine_json(const MachineConfig& m, const std::optional<MachineStatus>& status,
                  std::optional<std::int64_t> current_job) {
  json transport{{"kind", std::string(to_string(m.transport.kind))}};
  switch (m.transport.kind) {
    case TransportKind::sim:
      transport["sim_speedup"] = m.transport.sim_speedup;
      break;
    case TransportKind::serial:
    case TransportKind::modbus_rtu:
      transport["device"] = m.transport.device;
      transport["baud"] = m.transport.baud;
      break;
    case TransportKind::tcp:
    case TransportKind::modbus_tcp:
      transport["host"] = m.transport.host;
      transport["port"] = m.transport.port;
      break;
  }
  if (m.transport.kind == TransportKind::modbus_tcp ||
      m.transport.kind == TransportKind::modbus_rtu)
    transport["unit_id"] = m.transport.unit_id;
  if (!m.transport.sim_faults.empty()) transport["faults"] = m.transport.sim_faults;
  json out{{"name", m.name},
           {"transport", transport},
           {"dialect", m.dialect},
           {"time_profile", m.time_profile.empty() ? json(nullptr) : json(m.time_profile)},
           {"travel_mm", {{"x", m.travel.x_mm}, {"y", m.travel.y_mm}, {"z", m.travel.z_mm}}},
           {"safe_z_mm", m.safe_z_mm},
           {"auto_start", m.auto_start},
           {"current_job", current_job ? json(*current_job) : json(nullptr)}};
  if (status) {
    out["link"] = status->link;
    out["controller_state"] =
        status->controller_state.empty() ? json(nullptr) : json(status->controller_state);
    out["position_mm"] = {{"x", status->x_mm}, {"y", status->y_mm}, {"z", status->z_mm}};
    auto xyz = [](const std::optional<std::array<double, 3>>& p) {
      return p ? json{{"x", (*p)[0]}, {"y", (*p)[1]}, {"z", (*p)[2]}} : json(nullptr);
    };
    out["machine_position_mm"] = xyz(status->machine_position_mm);
    out["work_position_mm"] = xyz(status->work_position_mm);
    out["feed_mm_per_min"] =
        status->feed_mm_per_min ? json(*status->feed_mm_per_min) : json(nullptr);
    out["spindle_rpm"] = status->spindle_rpm ? json(*status->spindle_rpm) : json(nullptr);
    const auto& ov = status->overrides_percent;
    out["overrides_percent"] =
        ov ? json{{"feed", (*ov)[0]}, {"rapid", (*ov)[1]}, {"spindle", (*ov)[2]}} : json(nullptr);
    if (!status->last_error.empty()) out["last_error"] = status->last_error;
  }
  return out;
}

}  // namespace basso::server
