#pragma once
// Browser sessions for bassod's web page (docs/api.md, "The web page"). A browser cannot send a
// Bearer header on an EventSource, so POST /api/login trades the API token for a random session
// id in an HttpOnly, SameSite=Strict cookie that the daemon then accepts like the token.
// State-changing requests are also checked for their Origin (cross-site request forgery).

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace basso::server {

inline constexpr std::string_view session_cookie_name = "basso_session";

// The open sessions, in memory (a restart logs every browser out). Thread-safe.
class SessionStore {
 public:
  // lifetime: how long a session stays valid after login (default 12 h, one workshop shift and
  // a half). max_sessions: the oldest session is dropped beyond this many (default 256).
  explicit SessionStore(std::chrono::seconds lifetime = std::chrono::hours(12),
                        std::size_t max_sessions = 256)
      : lifetime_(lifetime), max_sessions_(max_sessions) {}
  // A new session id: 256 random bits from std::random_device, as 64 hex digits.
  std::string open();
  // True when `id` is open and not expired (expired sessions are dropped here).
  bool valid(std::string_view id);
  void close(std::string_view id);
  std::chrono::seconds lifetime() const { return lifetime_; }

 private:
  using clock = std::chrono::steady_clock;
  std::chrono::seconds lifetime_;
  std::size_t max_sessions_;
  std::mutex mutex_;
  std::map<std::string, clock::time_point, std::less<>> expiry_;
};

// The value of cookie `name` in a Cookie header ("a=1; basso_session=ab12"), "" when absent.
std::string cookie_value(std::string_view cookie_header, std::string_view name);

// The Set-Cookie value for a session id (Max-Age = lifetime; an empty id clears the cookie).
std::string session_set_cookie(std::string_view id, std::chrono::seconds lifetime);

// Whether a request's Origin / Sec-Fetch-Site say it comes from the page bassod served:
// Origin "http://<Host>" (or https), else Sec-Fetch-Site "same-origin" or "none". A request with
// neither header (curl, basso's own client) is not from a browser and passes when
// `require_browser_proof` is false.
bool same_origin(std::string_view origin, std::string_view sec_fetch_site, std::string_view host,
                 bool require_browser_proof);

}  // namespace basso::server
