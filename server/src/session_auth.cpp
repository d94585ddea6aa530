#include "basso/server/session_auth.h"

#include <array>
#include <random>

namespace basso::server {

std::string SessionStore::open() {
  std::random_device random;  // getrandom(2) / /dev/urandom on Linux
  static constexpr char hex[] = "0123456789abcdef";
  std::string id;
  for (int i = 0; i < 8; ++i) {
    const std::uint32_t word = random();
    for (int nibble = 0; nibble < 8; ++nibble) id.push_back(hex[(word >> (4 * nibble)) & 0xf]);
  }
  std::lock_guard lock(mutex_);
  while (expiry_.size() >= max_sessions_) {
    auto oldest = expiry_.begin();
    for (auto it = expiry_.begin(); it != expiry_.end(); ++it)
      if (it->second < oldest->second) oldest = it;
    expiry_.erase(oldest);
  }
  expiry_[id] = clock::now() + lifetime_;
  return id;
}

bool SessionStore::valid(std::string_view id) {
  if (id.size() != 64) return false;
  std::lock_guard lock(mutex_);
  auto it = expiry_.find(id);
  if (it == expiry_.end()) return false;
  if (it->second < clock::now()) {
    expiry_.erase(it);
    return false;
  }
  return true;
}

void SessionStore::close(std::string_view id) {
  std::lock_guard lock(mutex_);
  if (auto it = expiry_.find(id); it != expiry_.end()) expiry_.erase(it);
}

std::string cookie_value(std::string_view header, std::string_view name) {
  std::size_t pos = 0;
  while (pos < header.size()) {
    auto end = header.find(';', pos);
    if (end == std::string_view::npos) end = header.size();
    std::string_view item = header.substr(pos, end - pos);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    auto eq = item.find('=');
    if (eq != std::string_view::npos && item.substr(0, eq) == name)
      return std::string(item.substr(eq + 1));
    pos = end + 1;
  }
  return "";
}

std::string session_set_cookie(std::string_view id, std::chrono::seconds lifetime) {
  const auto age = id.empty() ? 0 : lifetime.count();
  return std::string(session_cookie_name) + "=" + std::string(id) +
         "; Path=/; HttpOnly; SameSite=Strict; Max-Age=" + std::to_string(age);
}

bool same_origin(std::string_view origin, std::string_view sec_fetch_site, std::string_view host,
                 bool require_browser_proof) {
  if (!origin.empty()) {
    if (host.empty()) return false;
    const std::string h(host);
    return origin == "http://" + h || origin == "https://" + h;
  }
  if (!sec_fetch_site.empty()) return sec_fetch_site == "same-origin" || sec_fetch_site == "none";
  return !require_browser_proof;
}

}  // namespace basso::server
