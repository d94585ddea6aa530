#pragma once
// "GRBL check": every line of a program that GRBL 1.1 would answer with error:N, with GRBL's
// number and basso's explanation. Lines are interpreted as GRBL would: a rejected line changes
// nothing and the next line runs against the unchanged state (gcode_interpreter.h, dialect grbl).

#include <string>
#include <string_view>
#include <vector>

#include "basso/cam/gcode/gcode_interpreter.h"

namespace basso::cam {

struct GrblRejection {
  int line = 0;           // 1-based
  int column = 0;         // 1-based column of the offending word
  int grbl_error = 0;     // GRBL's error number (grbl_codes.h)
  std::string message;    // basso's explanation
  std::string grbl_text;  // GRBL's description of the number
};

struct GrblCheckResult {
  std::vector<GrblRejection> rejections;
  int lines = 0;             // lines read
  std::size_t rejected = 0;  // lines GRBL would reject (all of them, even past the cap)
  std::size_t moves = 0;     // moves the accepted lines produced
};

// Checks a whole program. `max_rejections` caps the list (0 = no cap); checking continues.
// Lines starting with '$' (GRBL system commands) are not G-code and are skipped.
GrblCheckResult check_grbl(std::string_view program, std::size_t max_rejections = 0);

}  // namespace basso::cam
