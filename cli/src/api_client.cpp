#include "basso/cli/api_client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

namespace basso::cli {

using nlohmann::json;

Result<HttpClient> api_client(const std::optional<std::string>& server_flag) {
  std::string url = "http://127.0.0.1:8080";
  if (const char* env = std::getenv("BASSO_SERVER"); env && *env) url = env;
  if (server_flag) url = *server_flag;
  auto parsed = parse_server_url(url);
  if (!parsed) {
    Error e = parsed.error();
    e.field = "--server";
    return std::unexpected(e);
  }
  const char* token = std::getenv("BASSO_API_TOKEN");
  return HttpClient(*parsed, token ? token : "");
}

Error api_error(const HttpResponse& r) {
  json j = json::parse(r.body, nullptr, false);
  if (!j.is_object() || !j.contains("error") || !j["error"].is_object())
    return Error{ErrorCode::internal,
                 "HTTP " + std::to_string(r.status) + " without an error body"};
  const json& e = j["error"];
  Error out{ErrorCode::internal, e.value("message", "")};
  const std::string code = e.value("code", "internal");
  for (int i = 0; i <= static_cast<int>(ErrorCode::internal); ++i)
    if (to_string(static_cast<ErrorCode>(i)) == code) out.code = static_cast<ErrorCode>(i);
  out.field = e.value("field", "");
  out.file = e.value("file", "");
  out.line = e.value("line", 0);
  out.column = e.value("column", 0);
  return out;
}

std::string input_content_type(const std::string& path) {
  auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "png") return "image/png";
  if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
  if (ext == "tif" || ext == "tiff") return "image/tiff";
  if (ext == "bmp") return "image/bmp";
  if (ext == "nc" || ext == "gcode" || ext == "ngc" || ext == "tap" || ext == "gc" || ext == "cnc")
    return "text/x-gcode";
  return "application/octet-stream";
}

namespace {

std::string fmt(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

std::string duration(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "--:--";
  const long t = std::lround(s);
  return t >= 3600 ? fmt("%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60)
                   : fmt("%ld:%02ld", t / 60, t % 60);
}

}  // namespace

std::string job_line(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (!j.is_object()) return "(unreadable job)";
  const std::string machine = j["machine"].is_string() ? j["machine"].get<std::string>() : "-";
  return fmt("#%-5lld %-12s %-10s %-24s %5.1f%%  %lld/%lld lines", j.value("id", 0LL),
             j.value("state", "").c_str(), machine.c_str(),
             j.value("name", "").substr(0, 24).c_str(), j.value("progress_percent", 0.0),
             j.value("lines_acked", 0LL), j.value("lines_total", 0LL));
}

std::string job_details(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (!j.is_object()) return "(unreadable job)\n";
  std::string out = job_line(text) + "\n";
  for (const char* k : {"created_at", "started_at", "finished_at"})
    if (j[k].is_string()) out += fmt("  %-16s %s\n", k, j[k].get<std::string>().c_str());
  if (j["estimated_seconds"].is_number())
    out += "  estimated        " + duration(j["estimated_seconds"].get<double>()) + "\n";
  if (j["eta_seconds"].is_number())
    out += "  eta              " + duration(j["eta_seconds"].get<double>()) + "\n";
  if (j.value("last_acked_line", 0) > 0)
    out += fmt("  last acked line  %lld\n", j.value("last_acked_line", 0LL));
  for (auto it = j["stage_timings"].begin(); it != j["stage_timings"].end(); ++it)
    out += fmt("  %-16s %.3f s\n", it.key().c_str(), it->get<double>());
  for (const auto& w : j["warnings"]) out += "  warning: " + w.get<std::string>() + "\n";
  if (j["error"].is_object())
    out +=
        "  error: " + j["error"].value("code", "") + ": " + j["error"].value("message", "") + "\n";
  out +=
      fmt("  files: /api/jobs/%lld/files/{relief.png,relief.stl,preview.png,program.nc,carved.png,"
          "error-map.png,report.json}\n",
          j.value("id", 0LL));
  return out;
}

std::string progress_bar(double percent, long long acked, long long total, double eta,
                         const std::string& state, int width) {
  const double p = std::clamp(percent, 0.0, 100.0);
  const int filled = static_cast<int>(std::lround(p / 100.0 * width));
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(width - filled), '.') + "]";
  return bar + fmt(" %5.1f%%  %lld/%lld lines  ETA %s  %s", p, acked, total, duration(eta).c_str(),
                   state.c_str());
}

}  // namespace basso::cli
