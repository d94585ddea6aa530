#include "json_text.h"

#include <vector>

#include "basso/base/text_position.h"

namespace basso::server {

using nlohmann::json;

namespace {

// Length of the well-formed UTF-8 sequence at text[i], 0 when ill-formed (RFC 3629, table 3-7 of
// the Unicode standard).
std::size_t sequence_length(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = c >= 0xC2 && c <= 0xDF   ? 2
                  : c >= 0xE0 && c <= 0xEF ? 3
                  : c >= 0xF0 && c <= 0xF4 ? 4
                                           : 0;
  if (n == 0 || i + n > text.size()) return 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range
  if (c == 0xE0) lo = 0xA0;
  if (c == 0xED) hi = 0x9F;  // no surrogates
  if (c == 0xF0) lo = 0x90;
  if (c == 0xF4) hi = 0x8F;  // <= U+10FFFF
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

// The JSON path of the value being parsed, from the parser's callback events.
class PathTracker {
 public:
  bool on(json::parse_event_t event, const json& parsed) {
    using E = json::parse_event_t;
    if ((event == E::value || event == E::object_start || event == E::array_start) &&
        !stack_.empty() && stack_.back().array)
      ++stack_.back().index;
    if (event == E::object_start || event == E::array_start)
      stack_.push_back({event == E::array_start, -1, {}});
    else if ((event == E::object_end || event == E::array_end) && !stack_.empty())
      stack_.pop_back();
    else if (event == E::key && !stack_.empty() && parsed.is_string())
      stack_.back().key = parsed.get<std::string>();
    return true;
  }
  std::string path(const std::string& root) const {
    std::string p = root;
    for (const auto& level : stack_) {
      if (level.array)
        p += "[" + std::to_string(std::max(0, level.index)) + "]";
      else if (!level.key.empty())
        p += (p.empty() ? "" : ".") + utf8_lossy(level.key);
    }
    return p;
  }

 private:
  struct Level {
    bool array;
    int index;
    std::string key;
  };
  std::vector<Level> stack_;
};

}  // namespace

bool is_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequence_length(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string utf8_lossy(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequence_length(text, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

Result<json> parse_client_json(std::string_view text, const std::string& where) {
  PathTracker tracker;
  try {
    return json::parse(text, [&](int, json::parse_event_t event, json& parsed) {
      return tracker.on(event, parsed);
    });
  } catch (const json::parse_error& e) {
    const TextPosition at = text_position(text, e.byte);  // from nlohmann's byte offset
    Error err{ErrorCode::parse_error, "malformed JSON in " + where + ": " + utf8_lossy(e.what())};
    err.line = at.line;
    err.column = at.column;
    err.field = where;
    return std::unexpected(err);
  } catch (const json::out_of_range& e) {  // 1e400: the number overflows a double
    Error err{ErrorCode::invalid_spec,
              "number out of range in " + where + ": " + utf8_lossy(e.what())};
    err.field = tracker.path("");
    if (err.field.empty()) err.field = where;
    return std::unexpected(err);
  }
}

}  // namespace basso::server
