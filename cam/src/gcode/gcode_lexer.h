#pragma once
// Private: splits one G-code line into words (letter + number), dropping whitespace, comments,
// "%" lines and block delete, with the rules of a dialect (gcode_interpreter.h).

#include <string_view>
#include <vector>

#include "basso/cam/gcode/gcode_interpreter.h"

namespace basso::cam::detail {

struct Word {
  char letter = 0;   // upper case
  double value = 0;  // as written (units not applied)
  int column = 0;    // 1-based column of the letter in the raw line
};

// An error with GRBL's number for it.
struct LineError {
  Error error;
  int grbl = 0;
};

struct LexedLine {
  std::vector<Word> words;
  bool skipped = false;  // "%" line or block-deleted line: nothing to do
};

std::expected<LexedLine, LineError> lex_line(std::string_view line, int line_number,
                                             const ReaderOptions& options);

LineError line_error(ErrorCode code, int grbl, std::string message, const ReaderOptions& options,
                     int line, int column);

}  // namespace basso::cam::detail
