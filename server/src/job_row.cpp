#include "job_row.h"

#include <nlohmann/json.hpp>

namespace basso::server::job_row {

using nlohmann::json;

std::vector<Value> values(const Job& j) {
  json timings = json::array(), warnings = json::array();
  for (const auto& t : j.stage_timings)
    timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
  for (const auto& w : j.warnings) warnings.push_back(w);
  std::vector<Value> v{j.name,
                       j.machine,
                       std::string(to_string(j.state)),
                       std::string(to_string(j.input_kind)),
                       j.input_file,
                       j.spec_json,
                       std::int64_t{j.dry_run},
                       std::int64_t{j.start_requested},
                       j.created_ms,
                       j.updated_ms,
                       j.started_ms,
                       j.finished_ms,
                       j.lines_total,
                       j.lines_sent,
                       j.lines_acked,
                       j.last_acked_line,
                       j.resume_from_line,
                       j.estimated_seconds,
                       timings.dump(),
                       warnings.dump()};
  if (j.error)
    v.insert(v.end(), {std::string(to_string(j.error->code)), j.error->message, j.error->field});
  else
    v.insert(v.end(), {std::monostate{}, std::monostate{}, std::monostate{}});
  return v;
}

void read_lists(Job& j, const std::string& stage_timings, const std::string& warnings) {
  for (const auto& t : json::parse(stage_timings, nullptr, false))
    if (t.is_object()) j.stage_timings.push_back({t.value("stage", ""), t.value("seconds", 0.0)});
  for (const auto& w : json::parse(warnings, nullptr, false))
    if (w.is_string()) j.warnings.push_back(w.get<std::string>());
}

void read_error(Job& j, bool has_error, const std::string& code, const std::string& message,
                const std::string& field) {
  if (!has_error) return;
  ErrorCode c = ErrorCode::internal;  // a name this build does not know
  for (int i = 0; i <= static_cast<int>(ErrorCode::internal); ++i)
    if (to_string(static_cast<ErrorCode>(i)) == code) c = static_cast<ErrorCode>(i);
  Error e{c, message};
  e.field = field;
  j.error = e;
}

}  // namespace basso::server::job_row
