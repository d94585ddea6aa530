// `basso job ID` — one job's details; and the shared body of `basso start|pause|resume|cancel ID`.
#include <iostream>

#include "args.h"
#include "basso/cli/api_client.h"

namespace basso::cli {

namespace {

int fetch_and_print(const std::string& command, cli::HttpClient& client, const std::string& target,
                    const std::string& method) {
  auto r = client.request(method, target);
  if (!r) return report_error(command, r.error());
  if (r->status >= 400) return report_error(command, cli::api_error(*r));
  std::cout << cli::job_details(r->body);
  return 0;
}

}  // namespace

int run_job(std::span<const std::string> args) {
  ArgParser parser("basso job ID [--server URL]",
                   "Shows one job of bassod: state, progress, timings, errors.");
  parser.positionals(1, 1).option("server", "URL",
                                  "bassod URL (default $BASSO_SERVER or http://127.0.0.1:8080)");
  auto a = parser.parse_or_help(args, "job");
  if (!a) return a.error();
  auto client = cli::api_client(a->get("server"));
  if (!client) return report_error("job", client.error());
  return fetch_and_print("job", *client, "/api/jobs/" + a->positional[0], "GET");
}

// start, pause, resume, cancel: POST /api/jobs/ID/ACTION and print the job after it.
int run_job_action(const std::string& action, std::span<const std::string> args) {
  ArgParser parser("basso " + action + " ID [--server URL]",
                   "Asks bassod to " + action + " a job (POST /api/jobs/ID/" + action + ").");
  parser.positionals(1, 1).option("server", "URL",
                                  "bassod URL (default $BASSO_SERVER or http://127.0.0.1:8080)");
  auto a = parser.parse_or_help(args, action);
  if (!a) return a.error();
  auto client = cli::api_client(a->get("server"));
  if (!client) return report_error(action, client.error());
  return fetch_and_print(action, *client, "/api/jobs/" + a->positional[0] + "/" + action, "POST");
}

}  // namespace basso::cli
