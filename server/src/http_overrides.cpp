// POST /api/machines/{name}/override {"feed": "+10" | "-10" | "100"} or {"rapid": 100 | 50 | 25}:
// GRBL's real-time feed and rapid overrides for the job streaming on a machine (docs/api.md).
#include <nlohmann/json.hpp>

#include "api_json.h"
#include "http_api.h"
#include "json_depth.h"

namespace basso::server {

using nlohmann::json;

ApiResponse Api::machine_override(const std::string& name, const ApiRequest& req) {
  using Kind = StreamCommands::Kind;
  if (auto deep = check_json_depth(req.body, "body"); !deep) return error(deep.error());
  const json body = json::parse(req.body, nullptr, false);
  auto bad = [](const char* field, const char* message) {
    Error e{ErrorCode::invalid_argument, message};
    e.field = field;
    return error(e);
  };
  if (body.is_discarded() || !body.is_object() || body.size() != 1)
    return bad("override",
               "the body must be one of {\"feed\": \"+10\" | \"-10\" | \"100\"}, {\"rapid\": 100 | "
               "50 | 25}");
  std::optional<Kind> kind;
  if (body.contains("feed")) {
    const json& f = body["feed"];
    const std::string v = f.is_string() ? f.get<std::string>() : "";
    if (v == "+10")
      kind = Kind::feed_plus_10;
    else if (v == "-10")
      kind = Kind::feed_minus_10;
    else if (v == "100")
      kind = Kind::feed_100;
    else
      return bad("feed",
                 "must be \"+10\", \"-10\" or \"100\" (percent steps of GRBL's feed override)");
  } else if (body.contains("rapid")) {
    const json& r = body["rapid"];
    const int v = r.is_number_integer() ? r.get<int>() : 0;
    if (v == 100)
      kind = Kind::rapid_100;
    else if (v == 50)
      kind = Kind::rapid_50;
    else if (v == 25)
      kind = Kind::rapid_25;
    else
      return bad("rapid", "must be 100, 50 or 25 (GRBL's rapid override levels)");
  } else {
    return bad("override", "give \"feed\" or \"rapid\"");
  }
  if (auto posted = jobs_.post_override(name, *kind); !posted) return error(posted.error());
  const MachineConfig* m = jobs_.machine(name);
  ApiResponse r;
  r.status = 202;  // the controller applies it; the next status reports show it (overrides_percent)
  r.body = machine_json(*m, jobs_.machine_status(name), jobs_.machine_current_job(name)).dump();
  return r;
}

}  // namespace basso::server
