#include "http_api.h"

#include <charconv>
#include <map>
#include <nlohmann/json.hpp>

#include "api_json.h"
#include "basso/server/multipart.h"

namespace basso::server {

using nlohmann::json;

namespace {

ApiResponse json_response(int status, const json& body) {
  ApiResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false,
                     json::error_handler_t::replace);  // client bytes in messages: never a throw
  return r;
}

std::optional<std::int64_t> parse_id(std::string_view s) {
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::map<std::string, std::string> parse_query(const std::string& q) {
  std::map<std::string, std::string> out;
  std::size_t pos = 0;
  while (pos < q.size()) {
    auto amp = q.find('&', pos);
    std::string item = q.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    pos = amp == std::string::npos ? q.size() : amp + 1;
    auto eq = item.find('=');
    out[item.substr(0, eq)] = eq == std::string::npos ? "" : item.substr(eq + 1);
  }
  return out;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    auto slash = path.find('/', pos);
    if (slash == std::string::npos) slash = path.size();
    out.push_back(path.substr(pos, slash - pos));
    pos = slash + 1;
  }
  return out;
}

ApiResponse not_found(const std::string& what) {
  return Api::error(Error{ErrorCode::not_found, what});
}

ApiResponse method_not_allowed(const std::string& allow) {
  auto r =
      Api::error(Error{ErrorCode::conflict, "method not allowed here; allowed: " + allow}, 405);
  r.headers.emplace_back("Allow", allow);
  return r;
}

bool is_upload_target(const std::string& method, const std::string& target) {
  if (method != "POST") return false;
  const std::string path = target.substr(0, target.find('?'));
  return path == "/api/jobs" || path == "/api/uploads";
}

}  // namespace

bool constant_time_equal(std::string_view a, std::string_view b) {
  // Runs over the longer input whatever the contents; differs only by length otherwise.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

Api::Api(JobManager& jobs, EventBus& events, Metrics& metrics)
    : jobs_(jobs), events_(events), metrics_(metrics) {}

ApiResponse Api::error(const Error& e, int status) {
  return json_response(status ? status : http_status(e.code), error_json(e));
}

std::uint64_t Api::body_limit(const std::string& method, const std::string& target) const {
  return is_upload_target(method, target) ? jobs_.config().limits.max_upload_bytes : (1u << 20);
}

std::optional<ApiResponse> Api::precheck(const ApiRequest& req,
                                         std::optional<std::uint64_t> content_length) const {
  const std::string path = req.target.substr(0, req.target.find('?'));
  if (auto refused = access_check(req, path)) return refused;
  const std::uint64_t limit = body_limit(req.method, req.target);
  if (content_length && *content_length > limit) {
    auto r = error(
        Error{ErrorCode::too_large, "request body of " + std::to_string(*content_length) +
                                        " bytes is over the limit of " + std::to_string(limit) +
                                        " bytes (limits.max_upload_bytes)"});
    r.close = true;  // the body is never read
    return r;
  }
  if (req.method == "POST" && path == "/api/jobs") {
    const std::string type = media_type(req.content_type);
    if (type != "multipart/form-data" && type != "application/json") {
      auto r = error(Error{
          ErrorCode::unsupported_media_type,
          "POST /api/jobs takes multipart/form-data (file + spec) or application/json, not '" +
              req.content_type + "'"});
      r.close = true;
      return r;
    }
  }
  return std::nullopt;
}

ApiResponse Api::handle(const ApiRequest& req) {
  const auto q = req.target.find('?');
  const std::string path = req.target.substr(0, q);
  const std::string query = q == std::string::npos ? "" : req.target.substr(q + 1);
  ApiResponse r;
  try {
    r = route(req, path, query);
  } catch (const std::exception& e) {  // a bug: answer 500, keep serving
    r = error(Error{ErrorCode::internal, std::string("internal error: ") + e.what()});
  }
  metrics_.count_request(r.status);
  return r;
}

ApiResponse Api::route(const ApiRequest& req, const std::string& path, const std::string& query) {
  const auto parts = split_path(path);
  const std::string& m = req.method;
  if (auto web = route_web(req, path)) return std::move(*web);
  if (path == "/api/health") return m == "GET" ? health() : method_not_allowed("GET");
  if (path == "/metrics") {
    if (m != "GET") return method_not_allowed("GET");
    ApiResponse r;
    r.content_type = "text/plain; version=0.0.4; charset=utf-8";
    r.body = metrics_.render(jobs_.store().count_by_state());
    return r;
  }
  if (path == "/api/events") {
    if (m != "GET") return method_not_allowed("GET");
    ApiResponse r;
    r.event_stream = true;
    return r;
  }
  if (path == "/api/jobs") {
    if (m == "GET") return list_jobs(query);
    if (m == "POST") return submit_job(req);
    return method_not_allowed("GET, POST");
  }
  if (path == "/api/uploads") return m == "POST" ? upload(req) : method_not_allowed("POST");
  if (path == "/api/machines") return m == "GET" ? machines() : method_not_allowed("GET");
  if (parts.size() == 3 && parts[0] == "api" && parts[1] == "machines")
    return m == "GET" ? machine(parts[2]) : method_not_allowed("GET");
  if (parts.size() == 4 && parts[0] == "api" && parts[1] == "machines" && parts[3] == "override")
    return m == "POST" ? machine_override(parts[2], req) : method_not_allowed("POST");
  if (parts.size() >= 3 && parts[0] == "api" && parts[1] == "jobs") {
    auto id = parse_id(parts[2]);
    if (!id) return not_found("no job '" + parts[2] + "'");
    if (parts.size() == 3) {
      if (m == "GET") return get_job(*id);
      if (m == "DELETE") return job_action(*id, "delete", req);
      return method_not_allowed("GET, DELETE");
    }
    if (parts.size() == 4 && parts[3] == "transitions") {
      if (m != "GET") return method_not_allowed("GET");
      if (!jobs_.store().get(*id)) return not_found("no job " + parts[2]);
      json out = json::array();
      for (const auto& t : jobs_.store().transitions(*id))
        out.push_back({{"from", t.from.empty() ? json(nullptr) : json(t.from)},
                       {"to", t.to},
                       {"at_ms", t.at_ms},
                       {"reason", t.reason}});
      return json_response(200, {{"transitions", out}});
    }
    if (parts.size() == 5 && parts[3] == "3d")
      return m == "GET" ? job_3d(*id, parts[4], query, req) : method_not_allowed("GET");
    if (parts.size() == 5 && parts[3] == "files")
      return m == "GET" ? job_file(*id, parts[4], req) : method_not_allowed("GET");
    if (parts.size() == 4)
      return m == "POST" ? job_action(*id, parts[3], req) : method_not_allowed("POST");
  }
  return not_found("no route " + m + " " + path + " (see docs/api.md)");
}

ApiResponse Api::health() {
  const double up =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  return json_response(200, {{"status", "ok"},
                             {"version", "0.1.0"},
                             {"uptime_seconds", up},
                             {"machines", jobs_.config().machines.size()},
                             {"live_jobs", jobs_.store().count_live()}});
}

ApiResponse Api::list_jobs(const std::string& query) {
  auto q = parse_query(query);
  JobQuery jq;
  if (q.count("state")) {
    auto s = job_state_from(q["state"]);
    if (!s) {
      Error e{ErrorCode::invalid_argument, "unknown state '" + q["state"] + "'"};
      e.field = "state";
      return error(e);
    }
    jq.state = s;
  }
  if (q.count("machine")) jq.machine = q["machine"];
  for (auto [key, target, lo, hi] :
       {std::tuple{"limit", &jq.limit, 1, 1000}, std::tuple{"offset", &jq.offset, 0, 1 << 30}}) {
    if (!q.count(key)) continue;
    const std::string& text = q[key];
    int v = -1;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || p != text.data() + text.size() || v < lo || v > hi) {
      Error e{ErrorCode::invalid_argument, std::string(key) + " must be an integer in " +
                                               std::to_string(lo) + ".." + std::to_string(hi)};
      e.field = key;
      return error(e);
    }
    *target = v;
  }
  json list = json::array();
  for (const Job& j : jobs_.store().list(jq)) list.push_back(job_json(j));
  return json_response(200, {{"jobs", list}, {"limit", jq.limit}, {"offset", jq.offset}});
}

ApiResponse Api::get_job(std::int64_t id) {
  auto job = jobs_.store().get(id);
  if (!job) return not_found("no job " + std::to_string(id));
  return json_response(200, job_json(*job, jobs_.live(id)));
}

ApiResponse Api::machines() {
  json list = json::array();
  const std::string& self = jobs_.config().node_name;
  for (const auto& m : jobs_.config().machines) {
    json one = machine_json(m, jobs_.machine_status(m.name), jobs_.machine_current_job(m.name));
    one["node"] = self;
    list.push_back(std::move(one));
  }
  // Several nodes: the machines other nodes own, as the registry knows them (their live status
  // comes from the owner's "machine" events).
  for (const auto& o : jobs_.store().machine_owners()) {
    if (jobs_.machine(o.machine)) continue;
    std::optional<std::int64_t> current;
    for (JobState s : {JobState::streaming, JobState::paused})
      for (const Job& j : jobs_.store().list({.state = s, .machine = o.machine, .limit = 1}))
        current = j.id;
    list.push_back({{"name", o.machine},
                    {"node", o.node},
                    {"node_heartbeat_ms", o.heartbeat_ms},
                    {"link", "remote"},
                    {"transport", {{"kind", "remote"}}},
                    {"dialect", nullptr},
                    {"current_job", current ? json(*current) : json(nullptr)}});
  }
  return json_response(200, {{"machines", list}});
}

ApiResponse Api::machine(const std::string& name) {
  const MachineConfig* m = jobs_.machine(name);
  if (!m) return not_found("no machine '" + name + "'");
  return json_response(
      200, machine_json(*m, jobs_.machine_status(name), jobs_.machine_current_job(name)));
}

}  // namespace basso::server
