// The web page bassod serves (server/web, embedded): its files from the fixed allow-list of
// web_assets.h, the login that turns the API token into a session cookie, and the access rules
// every request passes (token or session; Origin check on state-changing requests).
#include <nlohmann/json.hpp>

#include "http_api.h"
#include "json_depth.h"
#include "web_assets.h"

namespace basso::server {

using nlohmann::json;

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string content_type_of(std::string_view name) {
  if (ends_with(name, ".html")) return "text/html; charset=utf-8";
  if (ends_with(name, ".js")) return "text/javascript; charset=utf-8";
  if (ends_with(name, ".css")) return "text/css; charset=utf-8";
  if (ends_with(name, ".json")) return "application/json";
  if (ends_with(name, ".svg")) return "image/svg+xml";
  return "text/plain; charset=utf-8";
}

// The page loads nothing from elsewhere: every fetch, script, style and image is same-origin.
constexpr const char* content_security_policy =
    "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action "
    "'self'";

ApiResponse asset_response(const WebAsset& asset, const ApiRequest& req) {
  ApiResponse r;
  r.headers.emplace_back("ETag", std::string(asset.etag));
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Content-Security-Policy", content_security_policy);
  r.headers.emplace_back("Referrer-Policy", "no-referrer");
  if (req.if_none_match == asset.etag) {
    r.status = 304;
    r.content_type.clear();
    return r;
  }
  r.content_type = content_type_of(asset.name);
  r.body = std::string(asset.content);
  return r;
}

bool is_page_path(const std::string& path) {
  return path == "/" || path == "/index.html" || path.starts_with("/web/");
}

ApiResponse only(const char* method) {
  auto r = Api::error(
      Error{ErrorCode::conflict, std::string("method not allowed here; allowed: ") + method}, 405);
  r.headers.emplace_back("Allow", method);
  return r;
}

bool state_changing(const std::string& method) {
  return method != "GET" && method != "HEAD" && method != "OPTIONS";
}

}  // namespace

std::optional<ApiResponse> Api::access_check(const ApiRequest& req, const std::string& path) const {
  const std::string& token = jobs_.config().api_token;
  const std::string session = cookie_value(req.cookie, session_cookie_name);
  const bool by_session = !token.empty() && !session.empty() && sessions_.valid(session);
  // A browser's request from another site must not act on the workshop's machines, token or not.
  if (state_changing(req.method) &&
      !same_origin(req.origin, req.sec_fetch_site, req.host, by_session))
    return error(
        Error{ErrorCode::invalid_argument, "cross-origin request refused: Origin '" + req.origin +
                                               "' is not this server (" + req.host + ")"},
        403);
  if (token.empty() || path == "/api/health" || path == "/api/session" || path == "/api/login" ||
      is_page_path(path))
    return std::nullopt;
  if (by_session || constant_time_equal(req.authorization, "Bearer " + token)) return std::nullopt;
  auto r = error(Error{ErrorCode::invalid_argument,
                       "missing or wrong API token: send 'Authorization: Bearer <token>' (or log "
                       "in on the web page)"},
                 401);
  r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"bassod\"");
  return r;
}

std::optional<ApiResponse> Api::route_web(const ApiRequest& req, const std::string& path) {
  const std::string& token = jobs_.config().api_token;
  const std::string session = cookie_value(req.cookie, session_cookie_name);
  if (is_page_path(path)) {
    if (req.method != "GET") return only("GET");
    const std::string name = path.starts_with("/web/") ? path.substr(5) : "index.html";
    for (const WebAsset& asset : web_assets())  // the allow-list: names are compared, never opened
      if (asset.name == name) return asset_response(asset, req);
    return error(Error{ErrorCode::not_found, "no web page file '" + name + "'"});
  }
  if (path == "/api/session") {
    if (req.method != "GET") return only("GET");
    const bool in = token.empty() || sessions_.valid(session) ||
                    constant_time_equal(req.authorization, "Bearer " + token);
    ApiResponse r;
    r.body = json{{"auth_required", !token.empty()}, {"authenticated", in}}.dump();
    return r;
  }
  if (path == "/api/login") {
    if (req.method != "POST") return only("POST");
    if (auto deep = check_json_depth(req.body, "body"); !deep) return error(deep.error());
    json body = json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object() || !body.contains("token") ||
        !body["token"].is_string()) {
      Error e{ErrorCode::invalid_argument, "the login body must be {\"token\": \"<API token>\"}"};
      e.field = "token";
      return error(e);
    }
    if (token.empty())
      return error(Error{ErrorCode::conflict, "no API token is configured: nothing to log in to"});
    if (!constant_time_equal(body["token"].get<std::string>(), token)) {
      Error e{ErrorCode::invalid_argument, "wrong API token"};
      e.field = "token";
      return error(e, 401);
    }
    ApiResponse r;
    r.headers.emplace_back("Set-Cookie",
                           session_set_cookie(sessions_.open(), sessions_.lifetime()));
    r.body = json{{"authenticated", true}}.dump();
    return r;
  }
  if (path == "/api/logout") {
    if (req.method != "POST") return only("POST");
    if (!session.empty()) sessions_.close(session);
    ApiResponse r;
    r.headers.emplace_back("Set-Cookie", session_set_cookie("", sessions_.lifetime()));
    r.body = json{{"authenticated", false}}.dump();
    return r;
  }
  return std::nullopt;
}

}  // namespace basso::server
