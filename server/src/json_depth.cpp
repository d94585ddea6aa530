#include "json_depth.h"

#include "basso/base/text_position.h"

namespace basso::server {

Result<void> check_json_depth(std::string_view text, const std::string& where, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        const TextPosition at = text_position(text, i + 1);
        Error e{ErrorCode::invalid_spec, where + " nests arrays/objects deeper than " +
                                             std::to_string(max_depth) +
                                             " levels (the limit for JSON sent to bassod)"};
        e.field = where;
        e.line = at.line;
        e.column = at.column;
        return std::unexpected(e);
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

}  // namespace basso::server
