#pragma once
// Faults the simulated GRBL controller can be told to commit — by command-line flags
// (`basso sim grbl --error-at-line 120:20 ...`) or by API (GrblSimulator::inject). Line numbers
// count the G-code lines the controller received since power-on (1-based; `$` system commands
// are not counted), so with a fresh controller "line k" is the k-th line of the streamed program.
// 0 / negative = off.

#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::sim {

// One "error@K:N" fault: answer error:code for line k (and do not execute it).
struct LineErrorFault {
  int line = 0;
  int code = 20;  // 20 = unsupported command
  friend bool operator==(const LineErrorFault&, const LineErrorFault&) = default;
};

struct GrblFaults {
  std::vector<LineErrorFault> errors;  // each listed line answers its error (any number of them)
  int alarm_at_line = 0;               // raise ALARM:alarm_code when line k arrives
  double alarm_at_s = -1;              // raise ALARM:alarm_code this many seconds after power-on
  int alarm_code = 1;                  // 1 = hard limit
  int reset_at_line = 0;               // reset (power glitch): drop everything, print the banner
  int disconnect_at_line = 0;          // drop the link when line k arrives
  int stop_answering_at_line = 0;      // from line k: read nothing, answer nothing (hung firmware)
  double slow_ms_per_line = 0;    // extra wall time each line takes to parse (slow consumer), ms
  bool split_replies = false;     // write every reply burst in two pieces, 2 ms apart
  std::vector<int> garble_lines;  // the ok for each listed line arrives garbled ("o#k")
};

// Parses one `--fault` spec: "error@K:N", "alarm@K:N", "alarm-at-s@T:N", "reset@K",
// "disconnect@K", "silent@K", "slow@MS", "split", "garble@K". error@ and garble@ add to a list
// (each listed line faults); the other kinds happen once, so giving one twice is invalid_argument,
// as is a malformed spec (the message names it).
Result<void> apply_fault_spec(std::string_view spec, GrblFaults& faults);

}  // namespace basso::sim
