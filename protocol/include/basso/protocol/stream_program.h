#pragma once
// A G-code program made ready for streaming: comments and whitespace stripped, blank lines
// dropped, every line checked against the controller's line limit, each line remembering the
// line number it had in the source file (so errors name the line the user sees in an editor).
// Shared by the GRBL and the Modbus streamers.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::protocol {

struct ProgramLine {
  std::size_t source_line = 0;   // 1-based line number in the source text
  std::string text;              // cleaned text, without line ending
  double estimated_seconds = 0;  // caller's run-time estimate for this line (0 = unknown)
};

struct StreamProgram {
  std::string name;  // file name or "<text>", used in messages
  std::vector<ProgramLine> lines;
  // Bytes on the wire for the whole program: every line plus its '\n'.
  std::uint64_t wire_bytes() const;
  // Sum of estimated_seconds; 0 when no estimate was given.
  double estimated_seconds() const;
};

// Strips `( ... )` and `;` comments, spaces, tabs and line endings, and upper-cases letters — the
// same cleaning as grbl's stream.py (`re.sub('\s|\(.*?\)','',line).upper()`), so character
// counting counts exactly the bytes GRBL's RX buffer will hold. `$` system commands keep their
// case-insensitive text upper-cased too (GRBL accepts both). Returns "" for a comment-only line.
std::string clean_gcode_line(std::string_view raw);

// Cleans every line of `text`. A cleaned line whose wire size (text + '\n') exceeds
// `max_line_bytes` is refused with too_large naming the source line (GRBL's line buffer is 80
// bytes; a longer line would be answered error:14 or, worse, overflow into the next line).
Result<StreamProgram> prepare_program(std::string_view text, std::string name,
                                      std::size_t max_line_bytes = 80);
// Reads and prepares a file; file_not_found / file_unreadable name the path.
Result<StreamProgram> load_program_file(const std::filesystem::path& path,
                                        std::size_t max_line_bytes = 80);

}  // namespace basso::protocol
