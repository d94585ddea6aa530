#pragma once
// The one driver loop of `basso stream` for every protocol: a StreamJob (GRBL session or Modbus
// session) is steered by the operator's keys on a terminal (h hold, r resume/continue, a abort,
// +/-/= feed override where the protocol has one), the signals of cli/interrupt.h (SIGUSR1 hold,
// SIGUSR2 resume, SIGINT/SIGTERM abort) and the controller-error policy below, with the progress
// bar of cli/progress_bar.h. Nothing here resumes on its own unless the operator asked for it in
// advance (--on-error continue, Modbus only).

#include <cstddef>
#include <optional>
#include <string>

#include "basso/protocol/stream_job.h"
#include "progress_bar.h"

namespace basso::cli {

// What happens when the controller rejects a line (the streamer has feed-held already).
enum class OnError {
  automatic,  // pause with a terminal on standard input, abort without one (nobody to answer)
  pause,      // wait for the operator: resume = skip the line and go on, abort = stop
  abort,      // abort at once (feed hold, then the controller's reset); exit 3
  skip,       // continue with the next line at once (`--on-error continue`, Modbus only)
};

// `--on-error` value → policy; nullopt value = automatic. `allow_continue` accepts "continue".
Result<OnError> parse_on_error(const std::optional<std::string>& value, bool allow_continue);

struct DriveResult {
  protocol::StreamProgress progress;                // final
  std::optional<protocol::StreamFault> aborted_on;  // the controller error the policy aborted for
  std::size_t paused_on_errors = 0;  // times the job entered paused_error (lines rejected)
};

// Drives `job` to a final state.
DriveResult drive_stream(protocol::StreamJob& job, ProgressBar& bar, OnError on_error);

// The progress to report: the controller error the driver aborted for in place of the abort; no
// fault once the job is done (a line the operator continued past is not a failure).
protocol::StreamProgress reported_progress(const DriveResult& result);

// Prints the closing line(s) common to every protocol and returns the exit status: 0 done (also
// after the operator continued past rejected lines), 2 rejected lines in check mode, 3 machine or
// link failure (a controller error the policy aborted on included), 4 aborted by the operator.
int stream_exit_status(const DriveResult& result, bool check_mode);

}  // namespace basso::cli
