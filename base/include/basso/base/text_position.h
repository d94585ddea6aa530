#pragma once
// Line and column of a byte offset in a text: for errors about files whose parser reports only a
// byte offset (a JSON parser's parse_error::byte). Shared by the heightmap sidecar reader (core)
// and the daemon's spec reader (server); the JSON library itself stays inside .cpp files.

#include <cstddef>
#include <string_view>

namespace basso {

struct TextPosition {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in bytes
};

// The position of the 1-based byte `byte` (1 = the first byte; nlohmann::json::parse_error::byte
// counts this way, naming the byte after the last one read). 0 and 1 give line 1, column 1; an
// offset past the end gives the position after the last byte.
TextPosition text_position(std::string_view text, std::size_t byte);

}  // namespace basso
