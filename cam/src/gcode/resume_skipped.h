#pragma once
// Private: what the lines before a resume line leave behind (resume_preamble.cpp): the
// interpreter's state, the frames of its numbers (resume_frames.h), and the program's plunge feed.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "gcode/gcode_block.h"
#include "resume_frames.h"

namespace basso::cam::detail {

// The program's lines, without their '\n' (a trailing '\r' stays: the interpreter drops it).
std::vector<std::string_view> split_lines(std::string_view text);

// The line's words sorted into a Block; nullopt for blank, comment-only and skipped lines.
std::optional<Block> block_of(std::string_view line, int number, const ReaderOptions& options);

// The state of the skipped lines, as the interpreter and the frames see it.
struct SkippedLines {
  ModalState state;
  Frames frames;
  std::optional<double> plunge_feed;  // last straight-down feed move before the line
  // Anywhere in the program, so also set by the first run after the line (the controller keeps
  // work offsets in EEPROM): G92 / G43.1 / G49 used, and the work offsets a G10 changes, with the
  // line of the first G10 doing so (0 = none).
  bool sets_g92 = false, sets_tlo = false;
  std::array<std::array<int, 3>, 6> changed_work{};
  bool spindle_was_on = false;  // M3/M4 before the line
};

// Executes lines 1..from_line-1. The plunge feed is the last straight-down feed move before the
// line, else the first one after it. Errors: the interpreter's, for the first line that fails.
Result<SkippedLines> run_skipped_lines(const std::vector<std::string_view>& lines, int from_line,
                                       const ReaderOptions& options);

}  // namespace basso::cam::detail
