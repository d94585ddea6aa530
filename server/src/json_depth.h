#pragma once
// A nesting limit for JSON from clients, checked on the text before any parser sees it:
// nlohmann's dump(), comparisons and copies recurse once per level, so a document 100,000 arrays
// deep overflows the stack (issue #10). Job requests are a few levels deep; 64 leaves room.
// Private to server/src.

#include <string>
#include <string_view>

#include "basso/base/error.h"

namespace basso::server {

// Deepest nesting of arrays and objects accepted in a request body or spec part (docs/api.md).
inline constexpr int kMaxJsonDepth = 64;

// invalid_spec (422) naming `where` (the field, e.g. "spec" or "body") and the line and column of
// the bracket that opens level max_depth + 1; ok otherwise. Brackets inside strings do not count
// (escapes honoured); the text need not be valid JSON — the parser reports that afterwards.
Result<void> check_json_depth(std::string_view text, const std::string& where,
                              int max_depth = kMaxJsonDepth);

}  // namespace basso::server
