// `basso jobs [--state S] [--machine M] [--limit N]` — bassod's jobs, newest first.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "basso/cli/api_client.h"

namespace basso::cli {

int run_jobs(std::span<const std::string> args) {
  ArgParser parser("basso jobs [--state STATE] [--machine NAME] [--limit N] [--server URL]",
                   "Lists bassod's jobs, newest first.");
  parser.positionals(0, 0)
      .option("state", "STATE",
              "only jobs in this state (queued, generating, ready, waiting, streaming, ...)")
      .option("machine", "NAME", "only jobs for this machine")
      .option("limit", "N", "at most N jobs (1..1000, default 50)")
      .option("server", "URL", "bassod URL (default $BASSO_SERVER or http://127.0.0.1:8080)");
  auto a = parser.parse_or_help(args, "jobs");
  if (!a) return a.error();
  auto client = cli::api_client(a->get("server"));
  if (!client) return report_error("jobs", client.error());
  std::string query;
  for (const char* key : {"state", "machine", "limit"})
    if (auto v = a->get(key)) query += (query.empty() ? "?" : "&") + std::string(key) + "=" + *v;
  auto r = client->request("GET", "/api/jobs" + query);
  if (!r) return report_error("jobs", r.error());
  if (r->status >= 400) return report_error("jobs", cli::api_error(*r));
  auto j = nlohmann::json::parse(r->body, nullptr, false);
  if (j.is_discarded())
    return report_error("jobs", Error{ErrorCode::protocol_error, "unreadable answer"});
  if (j["jobs"].empty()) std::cout << "no jobs\n";
  for (const auto& job : j["jobs"]) std::cout << cli::job_line(job.dump()) << "\n";
  return 0;
}

}  // namespace basso::cli
