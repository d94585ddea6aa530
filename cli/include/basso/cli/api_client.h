#pragma once
// Shared by the thin `basso` clients of bassod (submit, jobs, job, start, pause, resume, cancel):
// where the server is, the token, and turning API error bodies back into Errors.
//
// Server URL: --server URL, else $BASSO_SERVER, else http://127.0.0.1:8080. Token:
// $BASSO_API_TOKEN.

#include <optional>
#include <string>

#include "basso/base/error.h"
#include "basso/cli/http_client.h"

namespace basso::cli {

Result<HttpClient> api_client(const std::optional<std::string>& server_flag);

// The Error in a JSON error body ({"error": {"code", "message", ...}}); internal when the body is
// not one.
Error api_error(const HttpResponse& response);

// A Content-Type for an input file, from its extension (image/png, text/x-gcode, ...);
// application/octet-stream when unknown (the server then sniffs the bytes).
std::string input_content_type(const std::string& path);

// One line: "#12 waiting  router1  lion.png  45.0%  120/300 lines".
std::string job_line(const std::string& job_json);
// Several lines: the job's state, timestamps, progress, timings, warnings and error.
std::string job_details(const std::string& job_json);
// "[#########...........]  45.0%  120/300 lines  ETA 1:05  streaming"
std::string progress_bar(double percent, long long acked, long long total, double eta_seconds,
                         const std::string& state, int width = 30);

}  // namespace basso::cli
