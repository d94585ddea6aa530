// Api handlers for one job: artifacts and operator actions.
#include <chrono>
#include <ctime>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "api_json.h"
#include "basso/server/pipeline.h"
#include "http_api.h"
#include "json_depth.h"

namespace basso::server {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string http_date(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%a, %d %b %Y %H:%M:%S GMT", &tm);
  return buf;
}

}  // namespace

ApiResponse Api::job_file(std::int64_t id, const std::string& name, const ApiRequest& req) {
  const auto job = jobs_.store().get(id);
  if (!job) return error(Error{ErrorCode::not_found, "no job " + std::to_string(id)});
  const ArtifactInfo* info = nullptr;
  for (const auto& a : artifacts)
    if (name == a.file) info = &a;
  // Only the fixed artifact names are served: a request name is never joined into a path.
  if (!info)
    return error(Error{ErrorCode::not_found, "no artifact '" + name + "' (see docs/api.md)"});
  const fs::path file = jobs_.job_dir(id) / info->file;
  std::error_code ec;
  // On demand, from relief.png + sidecar, once generation has written them (and not while a
  // regeneration may be rewriting them).
  const bool relief_final = job->state != JobState::queued && job->state != JobState::generating;
  if (name == "relief.stl" && relief_final && !fs::exists(file, ec))
    if (auto made = make_relief_stl(jobs_.job_dir(id));
        !made && made.error().code != ErrorCode::file_not_found)
      return error(made.error());
  const auto size = fs::file_size(file, ec);
  if (ec)
    return error(
        Error{ErrorCode::not_found,
              std::string(info->file) + " is not (yet) made for job " + std::to_string(id)});
  const auto mtime = fs::last_write_time(file, ec);
  const auto ns = mtime.time_since_epoch().count();
  const std::string etag = "\"" + std::to_string(size) + "-" + std::to_string(ns) + "\"";
  const auto sys = std::chrono::file_clock::to_sys(mtime);
  const std::time_t secs = std::chrono::system_clock::to_time_t(
      std::chrono::time_point_cast<std::chrono::system_clock::duration>(sys));
  ApiResponse r;
  r.headers.emplace_back("ETag", etag);
  r.headers.emplace_back("Last-Modified", http_date(secs));
  r.headers.emplace_back("Cache-Control", "no-cache");
  if (!req.if_none_match.empty() && req.if_none_match == etag) {
    r.status = 304;
    r.content_type.clear();
    return r;
  }
  r.content_type = info->content_type;
  r.file = file;
  return r;
}

ApiResponse Api::job_action(std::int64_t id, const std::string& action, const ApiRequest& req) {
  static const std::pair<const char*, JobAction> names[] = {
      {"start", JobAction::start},   {"pause", JobAction::pause}, {"resume", JobAction::resume},
      {"cancel", JobAction::cancel}, {"retry", JobAction::retry}, {"delete", JobAction::remove}};
  std::optional<JobAction> a;
  for (const auto& [n, v] : names)
    if (action == n && !(v == JobAction::remove && req.method != "DELETE")) a = v;
  if (!a)
    return error(Error{ErrorCode::not_found,
                       "no action '" + action + "' (start, pause, resume, cancel, retry)"});
  std::optional<std::int64_t> from_line;
  if (*a == JobAction::retry && !req.body.empty()) {
    if (auto deep = check_json_depth(req.body, "body"); !deep) return error(deep.error());
    json body = json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object())
      return error(Error{ErrorCode::parse_error,
                         "retry body must be a JSON object like {\"from_line\": 120}"});
    if (body.contains("from_line")) {
      if (!body["from_line"].is_number_integer()) {
        Error e{ErrorCode::invalid_argument, "must be an integer line number of program.nc"};
        e.field = "from_line";
        return error(e);
      }
      from_line = body["from_line"].get<std::int64_t>();
    }
  }
  auto r = jobs_.request(id, *a, from_line);
  if (!r) return error(r.error());
  if (*a == JobAction::remove) {
    ApiResponse gone;
    gone.status = 204;
    gone.content_type.clear();
    return gone;
  }
  ApiResponse ok;
  ok.status = r->pending ? 202 : 200;
  json body = job_json(r->job, jobs_.live(id));
  if (r->command_id > 0)  // carried out (or being carried out) by the machine's node
    body["command"] = {
        {"id", r->command_id}, {"node", r->node}, {"state", r->pending ? "running" : "done"}};
  ok.body = body.dump();
  return ok;
}

}  // namespace basso::server
