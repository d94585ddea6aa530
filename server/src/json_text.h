#pragma once
// Private: reading client JSON and text fields so that every client mistake is a 4xx with the
// field, never a 500 (issue 18 item 7): numbers out of range and ill-formed UTF-8.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "basso/base/error.h"

namespace basso::server {

// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, <= U+10FFFF).
bool is_utf8(std::string_view text);

// `text` with each ill-formed UTF-8 sequence replaced by U+FFFD, so it can go into a JSON answer.
std::string utf8_lossy(std::string_view text);

// Parses client JSON. parse_error (400) with line and column for malformed text; invalid_spec
// (422) with the JSON path (`where` + ".a[2].b") for a number out of the double's range. Messages
// are valid UTF-8 whatever the input was.
Result<nlohmann::json> parse_client_json(std::string_view text, const std::string& where);

}  // namespace basso::server
