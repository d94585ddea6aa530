#pragma once
// Resuming a program from a chosen line (retry after an interruption): the lines before it are
// skipped, and a safe preamble brings the machine to where that line starts:
//
//   G21|G20, G90, [G54..G59]     units, absolute distances, work offset as the program had them
//   M3|M4 S<rpm>                 spindle as it was before the line (omitted when it was off)
//   G4 P<s>                      spindle spin-up dwell (only with the spindle on)
//   G0 Z<safe>                   retract to safe Z (machine's safe_z_mm)
//   G0 X<x> Y<y>                 move above the line's start point
//   G1 Z<z> F<feed>              plunge to the start depth at the last programmed feed
//   G0|G1|G2|G3                  restore the modal motion mode the line relies on
//
// Position, feed, spindle and modes are replayed from the skipped lines. Programs using
// incremental distance (G91) or canned cycles before the line are refused (unsupported): the
// start point cannot be known safely.

#include <cstdint>
#include <string>
#include <string_view>

#include "basso/base/error.h"

namespace basso::server {

struct ResumePlan {
  std::string text;                 // preamble + lines from_line..end, '\n'-terminated
  int preamble_lines = 0;           // streamable lines in the preamble
  std::int64_t from_line = 1;       // program line the stream continues at
};

// from_line is 1-based in `program`; 1 returns the program unchanged (no preamble).
// invalid_argument when from_line is past the end.
Result<ResumePlan> plan_resume(std::string_view program, std::int64_t from_line, double safe_z_mm,
                               double spindle_dwell_s = 2.0);

}  // namespace basso::server
