#pragma once
// The HTTP API's routing and handlers, free of Beast: a request in, a response out. The Beast
// session (http_server.cpp) does the socket work and calls precheck() after the header and
// handle() after the body. Private to server/src.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "basso/server/event_bus.h"
#include "basso/server/http_server.h"
#include "basso/server/job_manager.h"
#include "basso/server/metrics.h"
#include "basso/server/session_auth.h"

namespace basso::server {

struct ApiRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // path and query
  std::string content_type;
  std::string authorization;
  std::string if_none_match;
  std::string cookie;          // the web page's session (session_auth.h)
  std::string origin;          // Origin, Sec-Fetch-Site, Host: the Origin check of
  std::string sec_fetch_site;  // state-changing requests
  std::string host;
  std::string last_event_id;  // SSE reconnect: the id of the last event the client saw
  std::string body;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::filesystem::path file;  // when set, the body is this file (artifacts)
  bool event_stream = false;   // GET /api/events: the session switches to SSE
  bool close = false;          // close the connection after this response
};

class Api {
 public:
  Api(JobManager& jobs, EventBus& events, Metrics& metrics);

  // After the header: authorization (401), content type (415) and declared length (413) checks,
  // so a refused upload is answered before its body is read. nullopt = go on reading.
  std::optional<ApiResponse> precheck(const ApiRequest& header_only,
                                      std::optional<std::uint64_t> content_length) const;
  // Largest body this request may have (uploads: limits.max_upload_bytes; else 1 MiB).
  std::uint64_t body_limit(const std::string& method, const std::string& target) const;
  ApiResponse handle(const ApiRequest& request);

  static ApiResponse error(const Error& error, int status = 0);
  EventBus& events() { return events_; }
  Metrics& metrics() { return metrics_; }

 private:
  ApiResponse route(const ApiRequest& request, const std::string& path, const std::string& query);
  ApiResponse list_jobs(const std::string& query);
  ApiResponse get_job(std::int64_t id);
  ApiResponse job_file(std::int64_t id, const std::string& name, const ApiRequest& request);
  ApiResponse job_action(std::int64_t id, const std::string& action, const ApiRequest& request);
  ApiResponse submit_job(const ApiRequest& request);
  ApiResponse submit_multipart(const ApiRequest& request);
  ApiResponse submit_json(const ApiRequest& request);
  ApiResponse upload(const ApiRequest& request);
  ApiResponse machines();
  ApiResponse machine(const std::string& name);
  ApiResponse health();
  // The web page (http_web.cpp): its files, login/logout/session, and the access rules.
  std::optional<ApiResponse> access_check(const ApiRequest& request, const std::string& path) const;
  std::optional<ApiResponse> route_web(const ApiRequest& request, const std::string& path);
  // POST /api/machines/{name}/override (http_overrides.cpp).
  ApiResponse machine_override(const std::string& name, const ApiRequest& request);
  // 3D data of a job (http_grids.cpp): "relief", "carved" grids and the "toolpath".
  ApiResponse job_3d(std::int64_t id, const std::string& what, const std::string& query,
                     const ApiRequest& request);

  JobManager& jobs_;
  EventBus& events_;
  Metrics& metrics_;
  mutable SessionStore sessions_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace basso::server
