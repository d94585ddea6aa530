// `basso submit INPUT [--spec job.json] [--machine NAME] [--dry-run] [--start] [--follow]` — sends
// a picture, heightmap or G-code program to bassod as a job; --follow shows its progress (SSE)
// until it ends. Exit 0 when the job ends done (or ready, for dry runs), else the job error's exit
// status.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "basso/base/file_io.h"
#include "basso/cli/api_client.h"
#include "progress_bar.h"

namespace basso::cli {
namespace {

using nlohmann::json;
constexpr const char* kName = "submit";

bool final_state(const std::string& s, bool dry_run) {
  return s == "done" || s == "failed" || s == "cancelled" || s == "interrupted" ||
         (dry_run && s == "ready");
}

int exit_for(const json& job) {
  const std::string s = job.value("state", "");
  if (s == "done" || s == "ready") return 0;
  if (s == "cancelled") return 4;
  if (job["error"].is_object()) {
    Error e{ErrorCode::internal, job["error"].value("message", "")};
    for (int i = 0; i <= static_cast<int>(ErrorCode::internal); ++i)
      if (to_string(static_cast<ErrorCode>(i)) == job["error"].value("code", ""))
        e.code = static_cast<ErrorCode>(i);
    std::cerr << "basso submit: job " << job.value("id", 0) << " " << s << ": " << e.message
              << "\n";
    return exit_status(e.code);
  }
  return 3;
}

// Follows job `id` over GET /api/events until it ends; --start starts it once it waits.
int follow(cli::HttpClient& client, std::int64_t id, bool dry_run, bool start) {
  ProgressBar bar(::isatty(STDERR_FILENO) == 1, std::chrono::milliseconds(0));
  json last;
  std::string shown_state;
  bool started = false;
  auto show = [&](const json& j) {
    const std::string state = j.value("state", "");
    const double eta = j["eta_seconds"].is_number() ? j["eta_seconds"].get<double>() : -1.0;
    const std::string line =
        cli::progress_bar(j.value("progress_percent", 0.0), j.value("lines_acked", 0LL),
                          j.value("lines_total", 0LL), eta, state);
    if (bar.on())
      bar.draw(line);
    else if (state != shown_state)
      std::cerr << line << "\n";
    shown_state = state;
  };
  auto refresh = [&]() -> bool {  // false = stop following
    auto r = client.request("GET", "/api/jobs/" + std::to_string(id));
    if (!r || r->status != 200) return false;
    last = json::parse(r->body, nullptr, false);
    show(last);
    const std::string s = last.value("state", "");
    if (start && !started && s == "waiting") {
      started = true;
      (void)client.request("POST", "/api/jobs/" + std::to_string(id) + "/start");
    }
    return !final_state(s, dry_run);
  };
  // follow_events uses a connection of its own; `client` stays free for the GETs in refresh().
  auto r = client.follow_events(
      "/api/events",
      [&](const std::string& type, const std::string& data) {
        json e = json::parse(data, nullptr, false);
        if (!e.is_object() || e.value("id", 0LL) != id) return true;
        if (type == "progress") {
          for (const char* k :
               {"state", "progress_percent", "lines_acked", "lines_total", "eta_seconds"})
            last[k] = e[k];
          show(last);
          return true;
        }
        return refresh();
      },
      std::chrono::hours(24 * 7), refresh);
  bar.finish();
  if (!r) return report_error(kName, r.error());
  return exit_for(last);
}

}  // namespace

int run_submit(std::span<const std::string> args) {
  ArgParser parser(
      "basso submit INPUT [--spec job.json] [--machine NAME] [--follow] [--server URL]",
      "Sends a picture, depth map (--heightmap) or G-code program to bassod as a job. The\n"
      "spec is the job spec of docs/job-spec.md plus \"bas_relief\" options (docs/api.md).");
  parser.positionals(1, 1)
      .option("spec", "FILE", "job spec JSON (required for pictures; optional for G-code)")
      .option("machine", "NAME", "machine to carve on (overrides the spec's \"machine\")")
      .option("name", "NAME", "job name (default: the input's file name)")
      .option("server", "URL", "bassod URL (default $BASSO_SERVER or http://127.0.0.1:8080)")
      .flag("dry-run", "generate and simulate only: the job stops at ready")
      .flag("heightmap", "the picture is a depth map (bright = near)")
      .flag("start", "start streaming as soon as the job waits for the operator (stock loaded!)")
      .flag("follow", "show progress until the job ends");
  auto a = parser.parse_or_help(args, kName);
  if (!a) return a.error();
  const std::string input = a->positional[0];
  auto bytes = read_whole_file(input, "job input");
  if (!bytes) return report_error(kName, bytes.error());
  std::string spec = "{}";
  if (auto path = a->get("spec")) {
    auto text = read_whole_file(*path, "job spec");
    if (!text) return report_error(kName, text.error());
    spec = *text;
  }
  std::vector<cli::FormField> fields = {{"spec", spec, "", "application/json"}};
  if (auto m = a->get("machine")) fields.push_back({"machine", *m});
  if (auto n = a->get("name")) fields.push_back({"name", *n});
  if (a->has("dry-run")) fields.push_back({"dry_run", "true"});
  if (a->has("heightmap")) fields.push_back({"input_kind", "heightmap"});
  const std::string filename =
      input.substr(input.find_last_of('/') == std::string::npos ? 0 : input.find_last_of('/') + 1);
  fields.push_back({"file", *bytes, filename, cli::input_content_type(input)});
  auto client = cli::api_client(a->get("server"));
  if (!client) return report_error(kName, client.error());
  auto [body, type] = cli::multipart_form(fields);
  auto r = client->request("POST", "/api/jobs", body, type);
  if (!r) return report_error(kName, r.error());
  if (r->status != 201) return report_error(kName, cli::api_error(*r));
  json job = json::parse(r->body, nullptr, false);
  const std::int64_t id = job.value("id", 0LL);
  std::cout << "job " << id << " submitted: " << r->header("location") << "\n" << std::flush;
  if (!a->has("follow")) {
    if (a->has("start"))
      (void)client->request("POST", "/api/jobs/" + std::to_string(id) + "/start");
    return 0;
  }
  return follow(*client, id, job.value("dry_run", false), a->has("start"));
}

}  // namespace basso::cli
