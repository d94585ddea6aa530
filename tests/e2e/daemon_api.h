#pragma once
// The few calls of bassod's HTTP API (docs/api.md) the end-to-end tests make, as JSON, each
// recording a gtest failure (with the answer or the transport error) when it does not succeed.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "basso/cli/http_client.h"

namespace basso::e2e {

// GET `target`: its JSON body when answered 200, else null (and a failure recorded).
inline nlohmann::json get_json(cli::HttpClient& c, const std::string& target) {
  auto r = c.request("GET", target);
  EXPECT_TRUE(r && r->status == 200) << target << ": " << (r ? r->body : r.error().to_string());
  return r && r->status == 200 ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json();
}

inline nlohmann::json get_job(cli::HttpClient& c, std::int64_t id) {
  return get_json(c, "/api/jobs/" + std::to_string(id));
}

// POST /api/jobs/<id>/<action> with a JSON body (or none): the HTTP status, 0 when unanswered.
inline int post_action(cli::HttpClient& c, std::int64_t id, const std::string& action,
                       const std::string& body = {}) {
  auto r = c.request("POST", "/api/jobs/" + std::to_string(id) + "/" + action, body,
                     body.empty() ? "" : "application/json");
  return r ? r->status : 0;
}

// POST /api/jobs as multipart (`spec` JSON and the input `file` of MIME `type`): the new job's
// id, 0 when not answered 201.
inline std::int64_t submit_job(cli::HttpClient& c, const std::string& file, const std::string& type,
                               const std::string& spec) {
  auto [body, ctype] =
      cli::multipart_form({{"spec", spec, "", "application/json"}, {"file", file, "in", type}});
  auto r = c.request("POST", "/api/jobs", body, ctype);
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : r.error().to_string());
  return r && r->status == 201 ? nlohmann::json::parse(r->body)["id"].get<std::int64_t>() : 0;
}

// Polls job `id` every `every` until `pred(job)` holds, the job cannot be read, or `limit` has
// passed; the last state seen.
template <class Pred>
nlohmann::json poll_job(cli::HttpClient& c, std::int64_t id, Pred pred,
                        std::chrono::milliseconds limit = std::chrono::seconds(60),
                        std::chrono::milliseconds every = std::chrono::milliseconds(20)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  nlohmann::json j;
  do {
    j = get_job(c, id);
    if (j.is_null() || pred(j)) break;
    std::this_thread::sleep_for(every);
  } while (std::chrono::steady_clock::now() < deadline);
  return j;
}

}  // namespace basso::e2e
