#pragma once
// Resuming a job's program from a chosen line (retry after an interruption): the lines before it
// are skipped, and the preamble of cam::resume_preamble (basso/cam/gcode/resume_preamble.h) — built
// on the G-code interpreter's modal state, with the machine's dialect and safe Z — brings the
// controller to where that line starts. A resume the preamble cannot make safe is refused
// (ErrorCode unsupported, naming the line and the reason).

#include <cstdint>
#include <string>
#include <string_view>

#include "basso/base/error.h"
#include "basso/server/config.h"

namespace basso::server {

struct ResumePlan {
  std::string text;            // preamble + lines from_line..end, '\n'-terminated
  int preamble_lines = 0;      // streamable lines in the preamble
  std::int64_t from_line = 1;  // program line the stream continues at
};

// from_line is 1-based in `program`; 1 returns the program unchanged (no preamble).
// invalid_argument when from_line is past the end.
Result<ResumePlan> plan_resume(std::string_view program, std::int64_t from_line,
                               const MachineConfig& machine, double spindle_dwell_s = 2.0);

}  // namespace basso::server
