#pragma once
// Faults the simulated GRBL controller can be told to commit — by command-line flags
// (`basso sim grbl --error-at-line 120:20 ...`) or by API (GrblSimulator::inject). Line numbers
// count the G-code lines the controller received since power-on (1-based; `$` system commands
// are not counted), so with a fresh controller "line k" is the k-th line of the streamed program.
// 0 / negative = off.

#include <string>
#include <string_view>

#include "basso/base/error.h"

namespace basso::sim {

struct GrblFaults {
  int error_at_line = 0;           // answer error:error_code for line k (and do not execute it)
  int error_code = 20;             // 20 = unsupported command
  int alarm_at_line = 0;           // raise ALARM:alarm_code when line k arrives
  double alarm_at_s = -1;          // raise ALARM:alarm_code this many seconds after power-on
  int alarm_code = 1;              // 1 = hard limit
  int reset_at_line = 0;           // reset (power glitch): drop everything, print the banner
  int disconnect_at_line = 0;      // drop the link when line k arrives
  int stop_answering_at_line = 0;  // from line k: read nothing, answer nothing (hung firmware)
  double slow_ms_per_line = 0;     // extra wall time each line takes to parse (slow consumer), ms
  bool split_replies = false;      // write every reply burst in two pieces, 2 ms apart
  int garble_at_line = 0;          // the ok for line k arrives garbled ("o#k")
};

// Parses one `--fault` spec: "error@K:N", "alarm@K:N", "alarm-at-s@T:N", "reset@K",
// "disconnect@K", "silent@K", "slow@MS", "split", "garble@K". invalid_argument names the spec.
Result<void> apply_fault_spec(std::string_view spec, GrblFaults& faults);

}  // namespace basso::sim
